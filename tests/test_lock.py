"""The lock (requirements/lock.txt) against what it locks and what it is installed into.

The extras of ``pyproject.toml`` stay ranges for people who install the package into their own
environment; the lock is what the README's commands install. Each extra's packages must be in
the lock at a version its range admits (a new extra, or a package added to one, fails here until
``make lock`` is run), and the project's ``.venv`` must hold exactly the lock.
"""
from __future__ import annotations

import re
import sys
import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.version import Version

from scripts.lock_check import differences, installed, locked, normalise

ROOT = Path(__file__).resolve().parent.parent
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
LOCK = ROOT / "requirements" / "lock.txt"
OVERRIDES = ROOT / "requirements" / "overrides.txt"


def requirements_of_extras() -> list[tuple[str, Requirement]]:
    """Every ``(extra, requirement)`` of pyproject.toml; the project's own dependencies have the
    extra ``""``."""
    project = PYPROJECT["project"]
    pairs = [("", Requirement(text)) for text in project["dependencies"]]
    for extra, texts in project["optional-dependencies"].items():
        pairs += [(extra, Requirement(text)) for text in texts]
    return pairs


def overridden() -> dict[str, Requirement]:
    """The overrides' pins by normalised name: they replace a dependency's own pin in the lock."""
    lines = [line for line in OVERRIDES.read_text().splitlines() if line and line[0] != "#"]
    return {normalise(Requirement(line).name): Requirement(line) for line in lines}


@pytest.mark.parametrize("extra, requirement", requirements_of_extras(),
                         ids=[f"{e or 'project'}:{r.name}" for e, r in requirements_of_extras()])
def test_lock_holds_every_extra_package(extra, requirement):
    pins = locked(LOCK)
    name = normalise(requirement.name)
    assert name in pins, (f"extra {extra or '(project)'} names {requirement.name}, which "
                          f"requirements/lock.txt lacks: run `make lock`")
    assert Version(pins[name]) in requirement.specifier, (
        f"{requirement.name} is locked at {pins[name]}, outside {requirement} of extra "
        f"{extra or '(project)'}: run `make lock`")


def test_lock_pins_every_package_once_with_hashes():
    text = LOCK.read_text()
    entries = re.findall(r"^([A-Za-z0-9][^\s=]*)==(\S+) \\\n((?:    --hash=sha256:[0-9a-f]{64}"
                         r"(?: \\)?\n)+)", text, flags=re.M)
    names = [normalise(name) for name, _, _ in entries]
    assert len(names) == len(set(names)) == len(locked(LOCK)) > 0
    assert all(line.startswith((" ", "#")) or "==" in line for line in text.splitlines() if line)


def test_lock_applies_the_overrides():
    pins = locked(LOCK)
    for name, requirement in overridden().items():
        assert Version(pins[name]) in requirement.specifier, (name, pins[name], str(requirement))


def test_lock_is_for_the_python_bootstrap_checks():
    bootstrap = (ROOT / "scripts" / "bootstrap.sh").read_text()
    wanted = re.search(r'^lock_python="([\d.]+)"', bootstrap, flags=re.M).group(1)
    assert f"# Python {wanted}," in LOCK.read_text()
    assert f"--python-version {wanted}" in (ROOT / "scripts" / "lock.sh").read_text()


def test_venv_equals_the_lock():
    if Path(sys.prefix).resolve() != (ROOT / ".venv").resolve():
        pytest.skip(f"not the bootstrap's .venv ({sys.prefix}): its packages are not the lock's")
    assert differences(locked(LOCK), installed()) == []
