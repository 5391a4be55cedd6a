"""Mutation testing: planted bugs, and whether a case sees each one.

The catalogue (``mutants``, its TOML files in ``mutant_catalogue/``), the operator mutants
generated blind to the cases (``operator_mutants``, ``operator_run``), and ``bisect``, which
finds the commit a case's verdict changed at.
"""
