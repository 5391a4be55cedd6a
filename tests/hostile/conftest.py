# Case modules of the damaged-state corpus, imported only by its subprocesses (through
# --case-module): never collected for doctests, where they would raise, exit or join every
# other test's registry.
collect_ignore = ["state_cases.py", "boom_cases.py", "exit_cases.py", "slug_cases.py"]
