# The two commands of the README. Each sets everything up first (system packages, .venv).
.PHONY: conformance test bench setup lock test-latest clean

# Where PYTHONDONTWRITEBYTECODE is set (this machine kind sets it), every process of a run or a
# test run compiles the project's modules again: about 0.5 s a process, and a test run starts
# more than a hundred. The commands below write bytecode, into the work tree's __pycache__
# folders (ignored by git); measured on the runner's and CLI's tests, 10% of their CPU.
export PYTHONDONTWRITEBYTECODE :=

setup:
	./scripts/bootstrap.sh

# The full conformance run: every case against every oracle, writing reports/index.html.
conformance: setup
	MESA_SHADER_CACHE_DISABLE=true .venv/bin/conformance run --workers 2 --out reports

# The tests: unit, property, doctests, conformance cases through pytest, and the benchmarks run
# once each without timing (pytest-benchmark does not time under pytest-xdist: `make bench`
# does). One worker more than the cores: about a seventh of the workers' time is spent waiting
# (for a timeout being tested, a server, a subprocess's start), which the extra worker fills;
# two more oversubscribe (docs/measurements.md). At most 8: a worker holds the renderers and
# every case module (some hundreds of MB), and nproc may count cores a container's quota does
# not give. The tests that share an expensive fixture, and the cases of one oracle and one scene,
# stay in one worker (xdist_group marks, --dist loadgroup).
TEST_WORKERS ?= $(shell n=$$(( $$(nproc) + 1 )); echo $$(( n < 8 ? n : 8 )))
PARALLEL = -n $(TEST_WORKERS) --dist loadgroup --benchmark-disable
test: setup
	MESA_SHADER_CACHE_DISABLE=true .venv/bin/python -m pytest -m "not mutation" $(PARALLEL) --junitxml=reports/junit.xml

# The benchmarks, timed, one at a time (reference against oracle, saved in reports/benchmarks/ and
# imported by the next `conformance run`); BENCHMARK_LARGE=1 adds the large points.
bench: setup
	MESA_SHADER_CACHE_DISABLE=true .venv/bin/python -m pytest -m benchmark_suite -p no:xdist

# Refresh requirements/lock.txt to the newest releases the extras allow (commit it once `make test`
# passes on it).
lock:
	./scripts/lock.sh

# The suite on the newest release of everything, in a throw-away environment (.cache/latest): a
# warning of what the next `make lock` will meet. Not part of CI.
test-latest:
	./scripts/test_latest.sh $(PARALLEL)

clean:
	rm -rf .venv reports/index.html reports/cases reports/images reports/results.json
