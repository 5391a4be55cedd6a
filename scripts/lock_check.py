"""Compare an environment with the lock (requirements/lock.txt).

``python scripts/lock_check.py`` prints every difference between the running interpreter's
installed distributions and the lock, one a line, and exits 1 when there is any;
``--unlocked`` prints only the names installed but not locked (bootstrap removes them).
The project itself (``cg-conformance``, installed editable) is not in the lock.
"""

from __future__ import annotations

import re
import sys
from importlib import metadata
from pathlib import Path

LOCK = Path(__file__).resolve().parent.parent / "requirements" / "lock.txt"
PROJECT = "cg-conformance"
_PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s;\\]+)")


def normalise(name: str) -> str:
    """A distribution name as PEP 503 compares it: ``PyOpenGL`` and ``pyopengl`` are one."""
    return re.sub(r"[-_.]+", "-", name).lower()


def locked(lock: Path = LOCK) -> dict[str, str]:
    """The lock's pins, ``{normalised name: version}``."""
    pins = {}
    for line in lock.read_text().splitlines():
        match = _PIN.match(line)
        if match:
            pins[normalise(match.group(1))] = match.group(2)
    return pins


def installed() -> dict[str, str]:
    """The running interpreter's distributions, ``{normalised name: version}``, without the
    project itself."""
    found = {normalise(d.metadata["Name"]): d.version for d in metadata.distributions()}
    found.pop(PROJECT, None)
    return found


def differences(pins: dict[str, str], present: dict[str, str]) -> list[str]:
    """One line per package whose installed version is not the locked one, or that is on one
    side only."""
    lines = []
    for name in sorted(pins.keys() | present.keys()):
        want, have = pins.get(name), present.get(name)
        if want != have:
            lines.append(f"{name}: locked {want or '-'}, installed {have or '-'}")
    return lines


def main(argv: list[str]) -> int:
    pins, present = locked(), installed()
    if argv[1:] == ["--unlocked"]:
        print(" ".join(sorted(present.keys() - pins.keys())))
        return 0
    lines = differences(pins, present)
    print("\n".join(lines) if lines
          else f"the environment equals {LOCK.name} ({len(pins)} packages)")
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
