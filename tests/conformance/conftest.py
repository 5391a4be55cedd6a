# Case modules of the runner's and the scheduler's tests (some crash or hang on purpose):
# imported by those tests only, never collected (for doctests) where they would join every
# other test's registry.
collect_ignore = ["misbehaving_cases.py", "runner_cases.py", "scheduling_cases.py",
                  "slow_start_cases.py"]
