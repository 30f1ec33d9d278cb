"""Hydrodynamic tables: the zero-speed New Strip Method (thesis 2.3, 2.5.3, 2.7).

``hulls.load_hull("default" | offsets.toml | particulars.toml)`` gives a :class:`Hull`;
``tables.compute_tables(hull)`` the table dataset (docs/tables-format.md), ``write_tables`` and
``read_tables`` the file. The method as implemented is in docs/hydro.md.
"""
