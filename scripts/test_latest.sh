#!/usr/bin/env bash
# Meet the future early: the test suite in a throw-away environment (.cache/latest) holding the
# newest release of every package that pyproject.toml's ranges allow today (the overrides of
# requirements/overrides.txt kept), instead of requirements/lock.txt's.
# Run by `make test-latest`, before `make lock` and on a schedule: a release that breaks the suite
# is seen here before the lock moves to it. Not part of CI: the exit status is the suite's, and a
# failure is a warning about the next lock, not about this commit.
set -euo pipefail
cd "$(dirname "$0")/.."

LATEST=.cache/latest
./scripts/lock.sh --tools-only
rm -rf "$LATEST"
mkdir -p "$LATEST"
.cache/lock-tools/bin/uv pip compile pyproject.toml requirements/tools.in --all-extras \
  --override requirements/overrides.txt \
  --python-version 3.11 --python-platform x86_64-unknown-linux-gnu \
  --no-header --upgrade --quiet --output-file "$LATEST/requirements.txt"
python3 -m venv "$LATEST/venv"
"$LATEST/venv/bin/python" -m pip install -q --no-deps -r "$LATEST/requirements.txt"
"$LATEST/venv/bin/python" -m pip install -q --no-deps --no-build-isolation -e .

echo "test-latest: packages at another version than the lock's:"
"$LATEST/venv/bin/python" scripts/lock_check.py | sed 's/^/  /' || true

status=0
MESA_SHADER_CACHE_DISABLE=true "$LATEST/venv/bin/python" -m pytest -m "not mutation" \
  --benchmark-storage="file://$LATEST/benchmarks" --junitxml="$LATEST/junit.xml" "$@" || status=$?
if [ "$status" -eq 0 ]; then
  echo "test-latest: the suite passes on today's newest releases; \`make lock\` can move to them"
else
  echo "test-latest: WARNING: the suite fails on today's newest releases (pytest exit $status):" \
       "fix it, or keep the lock where it is, before \`make lock\`" >&2
fi
exit "$status"
