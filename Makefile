# The two commands of the README. Each sets everything up first (system packages, .venv).
.PHONY: conformance test setup lock test-latest clean

setup:
	./scripts/bootstrap.sh

# The full conformance run: every case against every oracle, writing reports/index.html.
conformance: setup
	MESA_SHADER_CACHE_DISABLE=true .venv/bin/conformance run --workers 2 --out reports

# The tests: unit, property, doctests, conformance cases through pytest, and benchmarks.
test: setup
	MESA_SHADER_CACHE_DISABLE=true .venv/bin/python -m pytest -m "not mutation" --junitxml=reports/junit.xml

# Refresh requirements/lock.txt to the newest releases the extras allow (commit it once `make test`
# passes on it).
lock:
	./scripts/lock.sh

# The suite on the newest release of everything, in a throw-away environment (.cache/latest): a
# warning of what the next `make lock` will meet. Not part of CI.
test-latest:
	./scripts/test_latest.sh

clean:
	rm -rf .venv reports/index.html reports/cases reports/images reports/results.json
