"""moorcosim: FMI co-simulation of a moored ship-type floating structure.

The physics lives in the sub-packages (``mooring``, ``environment``, ...) and never imports
FMI code; the FMU adapters in ``fmus/`` map FMI variables onto these model objects.
"""

__version__ = "0.1.0"
