"""A pytest plugin: check your own scenes or renderer the way this project checks its own.

Installed with the package (entry point ``pytest11`` named ``conformance``), it offers:

- one fixture per oracle of ``oracles.ORACLES``, named ``<name>_oracle`` (``pyrender_oracle``,
  ``vtk_oracle``, ``mitsuba_oracle``..., and one for each oracle another package declares by
  an entry point, ``oracles.ENTRY_POINT_GROUP``): the oracle's adapter, built and checked once
  a session, or a skip that says why the renderer is not available here;
- :func:`assert_conforms`, which renders a scene with the reference pipeline and with an oracle
  and judges it as ``conformance compare`` and the run do (``conformance.judging.verdict``, with the
  suite's checks for the scene's content and the oracle, ``conformance.judging.scene_checks``), or
  with the criteria you give it. A known divergence (VTK's per-fragment lighting of a Gouraud scene)
  passes, as it does in the run; the returned metrics say by how much.

Example (a test file of another project)::

    from conformance.judging.criteria import AtLeast
    from conformance.pytest_plugin import assert_conforms

    def test_my_scene_renders_like_vtk(vtk_oracle):
        assert_conforms("my_scenes/teapot.toml", vtk_oracle)

    def test_my_scene_geometry_only(pyrender_oracle):
        assert_conforms("my_scenes/teapot.toml", pyrender_oracle,
                        metrics=["silhouette.mismatch_outside_edge", "depth.max_rel"])

    def test_my_renderer(my_renderer):     # any object with render(scene) -> RenderResult
        assert_conforms("cube", my_renderer, metrics={"color.ssim": AtLeast(0.95)})
"""
from __future__ import annotations

import os
from typing import TYPE_CHECKING

import pytest

from oracles import BUILTIN_ORACLES, ORACLES, OracleEntryPointError

if TYPE_CHECKING:
    from oracles.base import Oracle

_ADAPTERS: dict[str, Oracle] = {}
_AVAILABILITY: dict[str, tuple[bool, str]] = {}


def available_oracle(name: str):
    """The adapter of the oracle ``name``, or a pytest skip saying why it is not available here.

    Each oracle is built and checked once a process (its check may load a renderer).

    >>> available_oracle("trimesh").name
    'trimesh'
    """
    from oracles import get_oracle
    if name not in _AVAILABILITY:
        _ADAPTERS[name] = get_oracle(name)
        _AVAILABILITY[name] = _ADAPTERS[name].available()
    ok, why = _AVAILABILITY[name]
    if not ok:
        pytest.skip(f"oracle {name} not available: {why}")
    return _ADAPTERS[name]


def oracle_version(name: str) -> str:
    """What the oracle ``name``'s check said (its renderer and version), from the one check
    :func:`available_oracle` made in this process; a skip where it is not available.

    >>> oracle_version("trimesh").startswith("trimesh")
    True
    """
    available_oracle(name)
    return _AVAILABILITY[name][1]


def _oracle_fixture(name: str):
    def fixture():
        return available_oracle(name)
    fixture.__doc__ = f"The {name} oracle's adapter, or a skip saying why it is missing here."
    fixture.__name__ = f"{name}_oracle"
    return pytest.fixture(scope="session", name=f"{name}_oracle")(fixture)


# A clash of oracle names must not break the import of the plugin (pytest would print a
# traceback): the built-ins get their fixtures, and pytest_configure stops the session with it.
try:
    _NAMES, _TABLE_ERROR = list(ORACLES), None
except OracleEntryPointError as _exc:
    _NAMES, _TABLE_ERROR = list(BUILTIN_ORACLES), str(_exc)
for _name in _NAMES:
    globals()[f"{_name}_oracle"] = _oracle_fixture(_name)


def pytest_configure(config):
    """Stop the session with the one line of a clash of oracle names, if there is one."""
    if _TABLE_ERROR is not None:
        raise pytest.UsageError(_TABLE_ERROR)


def assert_conforms(scene, oracle, metrics=None, lit: bool | None = None) -> dict:
    """Render ``scene`` with the reference and with ``oracle``; fail unless they agree.

    Parameters
    ----------
    scene : Scene, str or path
        A scene (``reference_impl.scene.model.Scene``), a scene file, or the name of one in the
        project's ``scenes/``.
    oracle : str or adapter
        An oracle's name (skipped, with the reason, when it is not available here), an oracle
        fixture's adapter, or any object with ``render(scene) -> RenderResult`` (your renderer).
    metrics : list of str or dict, optional
        Which of the suite's checks to assert, by their metric keys (e.g. ``["depth.max_rel"]``),
        or a dict of metric key -> criterion (``conformance.judging.criteria``) over any key of
        ``conformance.judging.compare.measure``. Default: every check of
        ``conformance.judging.scene_checks.checks_for`` (the suite's criteria for the scene's
        content and the oracle; a renderer of yours is held to a depth buffer's geometry and colour
        SSIM).
    lit : bool, optional
        Compare the oracle's colour with the lit reference (default: when the oracle's
        ``capabilities`` hold ``"lit-color"``) or with the unlit base colours.

    Returns
    -------
    dict
        Every metric measured, for further assertions of your own.

    An oracle that raises ``oracles.base.NotSupported`` skips the test with its reason.

    >>> from reference_impl.pipeline import render
    >>> class Mine:                    # a renderer of your own (here, the reference itself)
    ...     def render(self, scene):
    ...         return render(scene)
    >>> assert_conforms("triangle", Mine())["depth.max_rel"]
    0.0
    """
    from conformance.judging.compare import judge, measure, unlit
    from conformance.judging.criteria import Criterion
    from conformance.judging.scene_checks import Check, checks_for
    from oracles.base import NotSupported
    from reference_impl.pipeline import render
    name = oracle if isinstance(oracle, str) else getattr(oracle, "name", type(oracle).__name__)
    known = name if name in ORACLES else None       # a renderer of yours: the generic checks
    scene = _scene(scene)
    defaults = checks_for(scene, known)
    checks: tuple[Check, ...]
    if metrics is None:
        checks = defaults
    elif isinstance(metrics, dict):
        given: dict[str, Criterion] = metrics
        checks = tuple(Check(key, key, criterion) for key, criterion in given.items())
    else:
        offered = [check.metric for check in defaults]
        unknown = [m for m in metrics if m not in offered]
        if unknown:
            raise ValueError(f"no criterion of `conformance compare` for {', '.join(unknown)} "
                             f"(known: {', '.join(offered)}); give a dict of criteria for "
                             f"other metrics")
        checks = tuple(check for check in defaults if check.metric in metrics)
    if isinstance(oracle, str):
        oracle = available_oracle(oracle)
    if not callable(getattr(oracle, "render", None)):
        pytest.skip(f"the {name} oracle has no render(scene): it renders no scenes")
    if lit is None:
        lit = "lit-color" in getattr(oracle, "capabilities", ())
    try:
        theirs = oracle.render(scene)
    except NotSupported as exc:
        pytest.skip(f"{scene.name}: not supported by {name}: {exc}")
    reference = render(scene)
    measured = measure(scene, known, reference, theirs, None if lit else render(unlit(scene)))
    failures = judge(scene, known, measured, checks).failures()
    if failures:
        pytest.fail(f"{scene.name} rendered by {name} does not conform to the reference "
                    f"({'lit' if lit else 'unlit'} colour):\n  " + "\n  ".join(failures),
                    pytrace=False)
    return dict(measured.metrics)


def _scene(scene):
    """A Scene from a Scene, a scene file or a suite scene's name; a bad file fails the test
    with the loader's one line."""
    from conformance.scenes import scene_path
    from reference_impl.scene.loader import SceneError, load_scene
    from reference_impl.scene.model import Scene
    if isinstance(scene, Scene):
        return scene
    try:
        return load_scene(scene_path(os.fspath(scene)))
    except SceneError as exc:
        pytest.fail(str(exc), pytrace=False)
