"""Oracles declared by other packages' entry points (group ``cg_conformance.oracles``).

Each test declares a distribution of its own the way pip installs one (a ``.dist-info`` folder
with ``METADATA`` and ``entry_points.txt`` beside the module, on ``sys.path``), so
``importlib.metadata`` finds it as it finds an installed package; the module names are unique
to each test, so no test sees another's import.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from oracles import (
    BUILTIN_ORACLES,
    ENTRY_POINT_GROUP,
    ORACLES,
    OracleEntryPointError,
    entry_point_oracles,
    get_oracle,
    oracle_class,
    oracle_origin,
    scene_oracles_from_entry_points,
)
from tests.conftest import ROOT

ORACLE_SOURCE = '''
class {cls}:
    name = "{name}"
    capabilities = frozenset({{"area"}})

    def available(self):
        return True, "{name} 1.0"
'''


def declare(folder: Path, dist: str, points: dict[str, str], modules: dict[str, str]) -> Path:
    """A distribution ``dist`` in ``folder`` declaring ``points`` (name -> "module:Class")
    and holding ``modules`` (module name -> source); returns ``folder``."""
    info = folder / f"{dist}-0.1.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(
        f"[{ENTRY_POINT_GROUP}]\n" + "".join(f"{k} = {v}\n" for k, v in points.items()))
    for module, source in modules.items():
        (folder / f"{module}.py").write_text(source)
    return folder


def test_get_oracle_entry_point_found(tmp_path, monkeypatch):
    declare(tmp_path, "planimeter", {"planimeter": "planimeter_ok:Planimeter"},
            {"planimeter_ok": ORACLE_SOURCE.format(cls="Planimeter", name="planimeter")})
    monkeypatch.syspath_prepend(str(tmp_path))
    assert list(ORACLES)[:len(BUILTIN_ORACLES)] == list(BUILTIN_ORACLES)
    assert ORACLES["planimeter"] == "planimeter_ok:Planimeter"
    assert get_oracle("planimeter").available() == (True, "planimeter 1.0")
    assert oracle_origin("planimeter") == "entry point of planimeter 0.1"
    assert scene_oracles_from_entry_points() == {}     # no render: not a 3D oracle


def test_get_oracle_unknown_names_entry_points(tmp_path, monkeypatch):
    declare(tmp_path, "counted", {"counted": "counted_ok:Counted"},
            {"counted_ok": ORACLE_SOURCE.format(cls="Counted", name="counted")})
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(KeyError, match="known: .*counted"):
        get_oracle("no-such-oracle")


def test_entry_point_oracles_clash_with_builtin(tmp_path, monkeypatch):
    declare(tmp_path, "fakevtk", {"vtk": "fakevtk_mod:Vtk"},
            {"fakevtk_mod": ORACLE_SOURCE.format(cls="Vtk", name="vtk")})
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(OracleEntryPointError) as raised:
        entry_point_oracles()
    message = str(raised.value)
    assert "fakevtk_mod:Vtk of fakevtk 0.1" in message
    assert f"the built-in oracle vtk ({BUILTIN_ORACLES['vtk']})" in message
    assert "\n" not in message
    with pytest.raises(OracleEntryPointError):
        list(ORACLES)


def test_entry_point_oracles_clash_between_packages(tmp_path, monkeypatch):
    for dist in ("first", "second"):
        declare(tmp_path / dist, dist, {"twin": f"{dist}_twin:Twin"},
                {f"{dist}_twin": ORACLE_SOURCE.format(cls="Twin", name="twin")})
        monkeypatch.syspath_prepend(str(tmp_path / dist))
    with pytest.raises(OracleEntryPointError, match=r"twin = \w+_twin:Twin of \w+ 0.1 .* and "
                                                    r"the entry point twin = \w+_twin:Twin"):
        entry_point_oracles()


@pytest.mark.parametrize("target, source, message", [
    ("absent_module_xyz:Oracle", None,
     "oracle entry point broken = absent_module_xyz:Oracle of broken 0.1: no module named "
     "'absent_module_xyz'; install what it needs or remove the entry point"),
    ("broken_noclass:Oracle", "X = 1\n",
     "module broken_noclass has no class 'Oracle'; the value must be 'module:Class'"),
    ("broken_noname:Oracle",
     "class Oracle:\n    capabilities = frozenset()\n    def available(self):\n"
     "        return True, ''\n",
     "class Oracle has no name (oracles.base.Oracle)"),
    ("broken_noavailable:Oracle",
     "class Oracle:\n    name = 'broken'\n    capabilities = frozenset()\n",
     "class Oracle has no available (oracles.base.Oracle)"),
    ("broken_misnamed:Oracle", ORACLE_SOURCE.format(cls="Oracle", name="other"),
     "class Oracle is named 'other', not 'broken'; the entry point's name must be the "
     "oracle's"),
    ("broken_raises:Oracle", "raise RuntimeError('no licence')\n",
     "importing broken_raises raised RuntimeError: no licence"),
])
def test_oracle_class_broken_entry_point(tmp_path, monkeypatch, target, source, message):
    module = target.split(":")[0]
    declare(tmp_path, "broken", {"broken": target}, {} if source is None else {module: source})
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(OracleEntryPointError) as raised:
        oracle_class("broken")
    assert message in str(raised.value) and "\n" not in str(raised.value)
    assert "broken" in ORACLES          # listed all the same: doctor says what is wrong
    assert scene_oracles_from_entry_points() == {}


def _cli(folder: Path, *args: str) -> subprocess.CompletedProcess:
    """The command line with ``folder`` on the path (what an installed package adds)."""
    environment = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), str(folder)]),
                   "CONFORMANCE_ORACLE_CACHE": "off"}
    return subprocess.run([sys.executable, "-m", "conformance.cli", *args], capture_output=True,
                          text=True, cwd=ROOT, env=environment, timeout=300)


def test_doctor_entry_point_and_broken_one(tmp_path):
    declare(tmp_path, "planimeter", {"planimeter": "planimeter_cli:Planimeter",
                                     "broken": "absent_module_cli:Oracle"},
            {"planimeter_cli": ORACLE_SOURCE.format(cls="Planimeter", name="planimeter")})
    completed = _cli(tmp_path, "doctor")
    assert completed.returncode == 0, completed.stderr
    lines = {line.split()[0]: line for line in completed.stdout.splitlines()}
    assert list(lines)[:len(BUILTIN_ORACLES)] == list(BUILTIN_ORACLES)
    assert lines["planimeter"].split()[1] == "available"
    assert lines["planimeter"].endswith("planimeter 1.0 (entry point of planimeter 0.1)")
    assert lines["broken"].split()[1] == "MISSING"
    assert "no module named 'absent_module_cli'" in lines["broken"]
    assert "Traceback" not in completed.stdout + completed.stderr


def test_run_broken_entry_point_one_line(tmp_path):
    declare(tmp_path / "site", "broken", {"broken": "absent_module_run:Oracle"}, {})
    completed = _cli(tmp_path / "site", "run", "--oracle", "broken", "--out",
                     str(tmp_path / "out"))
    assert completed.returncode == 2
    assert completed.stderr.strip().splitlines() == [
        "conformance: error: oracle entry point broken = absent_module_run:Oracle of broken "
        "0.1: no module named 'absent_module_run'; install what it needs or remove the entry "
        "point"]


def test_doctor_name_clash_one_line(tmp_path):
    declare(tmp_path, "fakevtk", {"vtk": "fakevtk_cli:Vtk"}, {})
    completed = _cli(tmp_path, "doctor")
    assert completed.returncode == 2
    assert completed.stderr.startswith("conformance: error: oracle name clash: the entry point "
                                       "vtk = fakevtk_cli:Vtk of fakevtk 0.1")
    assert len(completed.stderr.strip().splitlines()) == 1


def _pytest(folder: Path, test_file: Path) -> subprocess.CompletedProcess:
    """pytest on ``test_file`` with the plugin, ``folder`` on the path, outside this project."""
    environment = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), str(folder)])}
    return subprocess.run([sys.executable, "-m", "pytest", "-p", "conformance.pytest_plugin",
                           "-p", "no:cacheprovider", "-q", str(test_file)], capture_output=True,
                          text=True, cwd=test_file.parent, env=environment, timeout=300)


def test_pytest_plugin_fixture_of_entry_point(tmp_path):
    declare(tmp_path / "site", "planimeter", {"planimeter": "planimeter_fixture:Planimeter"},
            {"planimeter_fixture": ORACLE_SOURCE.format(cls="Planimeter", name="planimeter")})
    test_file = tmp_path / "project" / "test_mine.py"
    test_file.parent.mkdir()
    test_file.write_text("def test_mine(planimeter_oracle):\n"
                         "    assert planimeter_oracle.available() == (True, 'planimeter 1.0')\n")
    completed = _pytest(tmp_path / "site", test_file)
    assert completed.returncode == 0, completed.stdout + completed.stderr
    assert "1 passed" in completed.stdout


def test_pytest_plugin_name_clash_usage_error(tmp_path):
    declare(tmp_path / "site", "fakevtk", {"vtk": "fakevtk_fixture:Vtk"}, {})
    test_file = tmp_path / "project" / "test_mine.py"
    test_file.parent.mkdir()
    test_file.write_text("def test_mine():\n    pass\n")
    completed = _pytest(tmp_path / "site", test_file)
    assert completed.returncode == 4          # pytest's usage error
    assert "ERROR: oracle name clash: the entry point vtk = fakevtk_fixture:Vtk" in \
        completed.stderr
    assert "Traceback" not in completed.stderr
