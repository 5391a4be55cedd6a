"""``conformance compare``, ``check`` and ``render``: one scene, the reference and the oracles."""
from __future__ import annotations

import math
import os
from pathlib import Path

from conformance.cli._common import error, output_file_problem
from conformance.judging.statuses import FAILING


def _load_and_render(name: str, lit_and_unlit: bool):
    """(scene, reference, unlit reference or None, the TOML of a mesh file's scene or None), or
    a one-line error message."""
    from conformance.judging.compare import unlit
    from conformance.mesh_scene import is_mesh_file, mesh_scene
    from conformance.scenes import scene_path
    from reference_impl.errors import InvalidInputError, one_line
    from reference_impl.pipeline import render
    from reference_impl.scene.loader import SceneError, load_scene
    text = None
    path = Path(name) if is_mesh_file(name) else scene_path(name)
    try:
        if is_mesh_file(name):
            scene, text = mesh_scene(path)
        else:
            scene = load_scene(path)
    except SceneError as exc:
        return str(exc)
    except (RecursionError, MemoryError) as exc:
        return f"{one_line(os.fspath(path), 200)}: {type(exc).__name__} while loading"
    try:
        reference = render(scene)
        return scene, reference, render(unlit(scene)) if lit_and_unlit else None, text
    except (SceneError, InvalidInputError) as exc:
        return str(exc)
    except MemoryError:
        return f"{scene.source}: render: out of memory"


def compare_command(args) -> int:
    """One scene (or mesh file) against one oracle, or several, judged as the run judges its
    cases; with several, where the reference and an oracle disagree, which oracles side with
    which (``conformance.recording.agreement``)."""
    from oracles import ORACLES, get_oracle
    names = list(dict.fromkeys(args.oracle or []))
    for name in names:
        if name not in ORACLES:
            return error(f"unknown oracle {name!r}; known: {', '.join(ORACLES)}")
        if not hasattr(get_oracle(name), "render"):
            return error(f"oracle {name!r} is a 2D oracle and renders no scenes")
    if args.all_oracles:
        from conformance.recording.agreement import ordered
        names = [n for n in ordered(ORACLES) if hasattr(get_oracle(n), "render")]
    if not names:
        return error("compare: expected --oracle NAME (repeatable) or --all-oracles")
    loaded = _load_and_render(args.scene, lit_and_unlit=True)
    if isinstance(loaded, str):
        return error(loaded)
    scene, reference, unlit_reference, scene_text = loaded
    if args.print_scene and scene_text is not None and not args.json:
        print(scene_text)
    if len(names) == 1:
        code, result, judged, _ = _compare_one(args, names[0], scene, reference,
                                               unlit_reference)
        if judged is None:
            return error(result["reason"], code=code)
        if scene_text is not None:
            result["scene_toml"] = scene_text
        _print_comparison(args, result, judged)
        return code
    return _compare_several(args, names, scene, reference, unlit_reference, scene_text)


def _compare_one(args, name: str, scene, reference, unlit_reference):
    """``name``'s render of the scene, measured and judged: (exit status, the result object,
    the judgement, the render), or (exit status, {"status", "reason"}, None, None) where the
    oracle gave no render to judge."""
    from conformance.judging.compare import judge, measure, visibility_level
    from conformance.judging.statuses import CRASH, NOT_SUPPORTED, SKIPPED
    from conformance.running.executor import LocalExecutor, default_timeout
    from oracles import get_oracle
    # The oracle renders in a worker process, stopped after --timeout seconds: a hanging or
    # crashing renderer costs one line, never the command.
    kind, value = LocalExecutor().render(name, scene, args.timeout or default_timeout(name))
    failed = {"unavailable": (3, SKIPPED, f"oracle {name} is not available: {value}"),
              "not-supported": (4, NOT_SUPPORTED,
                                f"{scene.source}: not supported by {name}: {value}")}
    if kind != "ok":
        code, status, reason = failed.get(kind, (5, CRASH, f"{scene.source}: oracle {name}: "
                                                           f"{value}"))
        return code, {"oracle": name, "status": status, "reason": reason}, None, None
    # An oracle that lights with the course's model is compared with the lit reference; one that
    # only draws base colours (pyrender's FLAT) with the unlit one.
    lit = "lit-color" in get_oracle(name).capabilities
    try:
        measured = measure(scene, name, reference, value, None if lit else unlit_reference)
    except Exception as exc:       # a render of the wrong shape or type from the oracle
        return 5, {"oracle": name, "status": CRASH,
                   "reason": f"{scene.source}: compare: the {name} render cannot be compared "
                             f"({type(exc).__name__}: {exc})"}, None, None
    judged = judge(scene, name, measured)
    result: dict = {"scene": scene.name, "oracle": name, "status": judged.status,
                    "color_reference": "lit" if lit else "unlit",
                    "visibility_level": visibility_level(reference, value),
                    "checks": judged.to_json()}
    for metric, number in measured.metrics.items():
        group, field = metric.split(".", 1)
        result.setdefault(group, {})[field] = number
    return (1 if judged.status in FAILING else 0), result, judged, value


def _print_comparison(args, result: dict, judged) -> None:
    """One oracle's comparison: its JSON object, or its lines."""
    from conformance.recording import jsonsafe
    if args.json:
        print(jsonsafe.dumps(result, indent=1))
        return
    for group in ("silhouette", "ids", "depth", "color", "pixels"):
        print(f"{group:<11}" + "  ".join(f"{k}={v:.4g}" for k, v in result[group].items()))
    print(f"visibility {result['visibility_level']}")
    for check, verdict in judged.verdicts:
        shown = verdict.value if isinstance(verdict.value, (int, float)) else math.nan
        print(f"{check.name:<15}{verdict.status:<17}{check.metric} = "
              f"{shown:.6g} ({check.criterion.text()})"
              + (f": {verdict.reason}" if verdict.reason else ""))
    print(f"status     {judged.status}")


def _compare_several(args, names, scene, reference, unlit_reference, scene_text) -> int:
    """Every oracle of ``names`` against the reference, then the agreement of all their renders:
    for each oracle the splits where it leaves the reference's camp (``sides``), and the
    renderer x renderer matrix. An oracle without a render (missing here, a feature it lacks,
    a crash) is reported and left out of the agreement. Exit status 1 when an oracle fails, 5
    when none fails and one crashed, else 0."""
    from conformance.judging.statuses import CRASH, FAIL, worst_status
    from conformance.recording import jsonsafe
    from conformance.recording.agreement import REFERENCE, oracle_sides, scene_agreement
    results, renders, judgements = {}, {REFERENCE: reference}, {}
    for name in names:
        _, result, judged, render = _compare_one(args, name, scene, reference, unlit_reference)
        result.pop("scene", None)
        results[name] = result
        if judged is not None:
            renders[name], judgements[name] = render, judged
    agreement = scene_agreement(renders) if len(renders) > 1 else None
    for name, result in results.items():
        if name in judgements:
            result["sides"] = oracle_sides(agreement, name) if agreement else []
    statuses = [result["status"] for result in results.values()]
    status = worst_status(statuses)
    out: dict = {"scene": scene.name, "status": status, "oracles": results,
                 "agreement": agreement}
    if scene_text is not None:
        out["scene_toml"] = scene_text
    if args.json:
        print(jsonsafe.dumps(out, indent=1))
    else:
        for name, result in results.items():
            print(f"== {name}: {result['status']}")
            if name in judgements:
                _print_comparison(args, result, judgements[name])
                for side in result["sides"]:
                    print(f"sides      {side['line']}")
            else:
                print(f"reason     {result['reason']}")
        if agreement:
            _print_agreement(agreement)
        print(f"status     {status}")
    return 1 if FAIL in statuses else 5 if CRASH in statuses else 0


def _print_agreement(agreement: dict) -> None:
    """The renderer x renderer matrix and every split, as lines."""
    names = agreement["names"]
    width = max(len(name) for name in names) + 2
    print(f"agreement  {agreement['pixels']} px where some renderer differs from the reference "
          f"({agreement['level']} level)")
    print(" " * (11 + width) + "".join(f"{name:>{width}}" for name in names))
    for name, row in zip(names, agreement["counts"]):
        print(" " * 11 + f"{name:<{width}}" + "".join(f"{count:>{width}}" for count in row))
    for split in agreement["splits"]:
        print(f"split      {split['line']}")


def check_command(args) -> int:
    """The reference alone: the scene loads and renders, and what the render holds."""
    import numpy as np

    from conformance.recording import jsonsafe
    from reference_impl.scene.graph import instances
    loaded = _load_and_render(args.scene, lit_and_unlit=False)
    if isinstance(loaded, str):
        return error(loaded)
    scene, reference, _, _ = loaded
    found = instances(scene)
    hit = np.isfinite(reference.depth)
    result = {"scene": scene.name, "width": scene.width, "height": scene.height,
              "instances": len(found),
              "triangles": sum(len(scene.meshes[i.mesh].faces) for i in found),
              "covered_pixels": int(reference.coverage.sum()),
              "depth_min": float(reference.depth[hit].min()) if hit.any() else None,
              "depth_max": float(reference.depth[hit].max()) if hit.any() else None,
              "color_min": float(reference.color.min()), "color_max": float(reference.color.max())}
    if args.json:
        print(jsonsafe.dumps(result, indent=1))
    else:
        print("  ".join(f"{k}={v}" for k, v in result.items()))
    return 0


def render_parser(commands):
    """The ``render`` subcommand's arguments."""
    render = commands.add_parser("render", help="render one scene through one renderer (or the "
                                                "reference) into a PNG or an .npz")
    render.add_argument("scene", help="a scene file, or the name of one in scenes/")
    render.add_argument("--oracle", required=True,
                        help="a 3D oracle's name, or 'reference' for this project's pipeline")
    render.add_argument("--out", type=Path, required=True,
                        help="FILE.png (colour) or FILE.npz (color, depth, ids)")


def render_command(args) -> int:
    """``conformance render``: one oracle's render of a scene, as FILE.png and FILE.npz."""
    import numpy as np

    from conformance.reporting.images import encode_png, to_rgb8
    from conformance.scenes import scene_path
    from oracles import ORACLES, NotSupported, get_oracle
    from reference_impl.errors import InvalidInputError
    from reference_impl.pipeline import render
    from reference_impl.scene.loader import SceneError, load_scene
    if args.out.suffix not in (".png", ".npz"):
        return error(f"{args.out}: the output must end in .png or .npz")
    refused = output_file_problem(args.out)
    if refused:
        return error(refused)
    if args.oracle != "reference" and args.oracle not in ORACLES:
        return error(f"unknown oracle {args.oracle!r}; known: reference, {', '.join(ORACLES)}")
    try:
        scene = load_scene(scene_path(args.scene))
        if args.oracle == "reference":
            result = render(scene)
        else:
            oracle = get_oracle(args.oracle)
            if not hasattr(oracle, "render"):
                return error(f"oracle {args.oracle!r} is a 2D oracle and renders no scenes")
            ok, why = oracle.available()
            if not ok:
                return error(f"oracle {args.oracle} is not available: {why}", code=3)
            result = oracle.render(scene)
    except (SceneError, InvalidInputError) as exc:
        return error(str(exc))
    except NotSupported as exc:
        return error(f"not supported by {args.oracle}: {exc}", code=4)
    import io

    from conformance.recording.healing import write_bytes_atomically
    if args.out.suffix == ".png":
        data = encode_png(to_rgb8(result.color))
    else:
        buffer = io.BytesIO()
        np.savez_compressed(buffer, color=result.color, depth=result.depth, ids=result.ids)
        data = buffer.getvalue()
    try:
        write_bytes_atomically(data, args.out)
    except OSError as exc:
        return error(f"{args.out}: cannot write the file ({exc.strerror or exc}); choose "
                      f"another --out")
    print(f"{args.out}: {result.color.shape[1]}x{result.color.shape[0]} from {args.oracle}")
    return 0
