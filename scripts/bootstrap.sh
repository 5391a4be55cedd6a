#!/usr/bin/env bash
# Set up everything the project needs on a fresh Debian machine, idempotently:
#   1. system packages: libosmesa6 (pyrender's OSMesa path loads it at run time) and chromium
#      (the report's browser test opens it headless; set APT_PACKAGES to leave it out),
#   2. a virtual environment in .venv holding exactly requirements/lock.txt (every package at one
#      version, checked against its hashes; a package the lock does not name is removed), and the
#      project itself, editable.
# The lock already holds PyOpenGL 3.1.9 in place of pyrender's PyOpenGL==3.1.0 pin (3.1.0's
# OSMesa binding fails to import; requirements/overrides.txt), so pip installs it without
# resolving (--no-deps): the lock is the resolution. `make lock` refreshes it.
# Re-running it is cheap: each step is skipped when it is already satisfied.
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON=${PYTHON:-python3}
VENV=${VENV:-.venv}

need_apt=()
APT_PACKAGES=${APT_PACKAGES:-libosmesa6 chromium}
for pkg in $APT_PACKAGES; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || need_apt+=("$pkg")
done
if [ ${#need_apt[@]} -gt 0 ]; then
  echo "bootstrap: installing system packages: ${need_apt[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need_apt[@]}"
fi

lock_python="3.11"
if [ "$("$PYTHON" -c 'import sys; print("%d.%d" % sys.version_info[:2])')" != "$lock_python" ]; then
  echo "bootstrap: $PYTHON is Python $("$PYTHON" -V 2>&1 | cut -d' ' -f2); requirements/lock.txt is for $lock_python (set PYTHON=python$lock_python)" >&2
  exit 2
fi
if [ ! -x "$VENV/bin/python" ]; then
  echo "bootstrap: creating $VENV"
  "$PYTHON" -m venv "$VENV"
fi
stamp="$VENV/.bootstrap-stamp"
want="$(cat requirements/lock.txt pyproject.toml scripts/bootstrap.sh | sha256sum | cut -d' ' -f1)"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  echo "bootstrap: installing requirements/lock.txt into $VENV"
  "$VENV/bin/python" -m pip install -q --no-deps --require-hashes -r requirements/lock.txt
  # The project's build runs with the locked setuptools: no build environment is fetched.
  "$VENV/bin/python" -m pip install -q --no-deps --no-build-isolation -e .
  # A venv made from an older lock may hold packages this one dropped.
  extra="$("$VENV/bin/python" scripts/lock_check.py --unlocked)"
  if [ -n "$extra" ]; then
    echo "bootstrap: removing packages the lock does not name: $extra"
    # shellcheck disable=SC2086
    "$VENV/bin/python" -m pip uninstall -q -y $extra
  fi
  echo "$want" > "$stamp"
fi
echo "bootstrap: ready ($VENV/bin/conformance)"
