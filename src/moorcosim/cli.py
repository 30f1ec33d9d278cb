"""The ``moorcosim`` command line.

Each sub-command lives in the module that owns its job; this file only wires them up, so
that adding a command is one entry in ``COMMANDS``.
"""

from __future__ import annotations

import argparse
import importlib
import sys

# name -> (module, help). The module provides add_arguments(parser) and run(args) -> int.
COMMANDS: dict[str, tuple[str, str]] = {
    "demo-line": ("moorcosim.demos.line_demo",
                  "one mooring line under the circular fairlead motion of thesis 4.4.1"),
    "build-fmus": ("moorcosim_fmus.build",
                   "build the FMI 2.0 co-simulation FMUs (MooringLine.fmu, ...) into --out"),
    "run": ("moorcosim_orchestrator.run",
            "co-simulate a case (vessel FMU + line FMUs) and write its results folder"),
    "plot": ("moorcosim_orchestrator.plots", "redraw the plots of a results folder"),
    "cases": ("moorcosim_orchestrator.casescmd", "list (and check) the case files"),
    "sweep": ("moorcosim_orchestrator.sweep",
              "run many cases on Dask distributed and gather one table, index and plots"),
    "tables": ("moorcosim.hydro.cli",
               "make the hydrodynamic table file (NSM strip theory) of a hull"),
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="moorcosim", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    modules = {}
    for name, (module, help_text) in COMMANDS.items():
        mod = importlib.import_module(module)
        p = sub.add_parser(name, help=help_text, description=help_text)
        mod.add_arguments(p)
        modules[name] = mod
    args = parser.parse_args(argv)
    return int(modules[args.command].run(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
