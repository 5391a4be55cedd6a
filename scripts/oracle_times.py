"""Measure each oracle's own time, for the per-oracle default timeouts of
conformance.running.executor.

    python scripts/oracle_times.py [ORACLE...] [--json FILE]

For a 3D oracle: every scene of the suite (scenes/*.toml) rendered once through the adapter's
``render`` (a scene it refuses is left out); for a 2D or mathematical oracle: every registered
case of it run once, the time inside the oracle's calls taken by
:class:`conformance.running.oracle_clock.TimedOracle`. Each oracle runs in a process of its own, one
after the other. Prints, per oracle, the slowest time and where, and the median.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def measure(name: str) -> dict:
    """``{"what", "times": {item: seconds}}`` for the oracle ``name``, in this process."""
    from oracles import get_oracle
    oracle = get_oracle(name)
    ok, why = oracle.available()
    if not ok:
        return {"what": f"unavailable: {why}", "times": {}}
    times = {}
    if hasattr(oracle, "render"):
        from oracles.base import NotSupported
        from reference_impl.scene.loader import load_scene
        oracle.render(load_scene(ROOT / "scenes" / "triangle.toml"))   # first-use set-up
        for path in sorted((ROOT / "scenes").glob("*.toml")):
            scene = load_scene(path)
            started = time.perf_counter()
            try:
                oracle.render(scene)
            except NotSupported:
                continue
            times[path.stem] = time.perf_counter() - started
        return {"what": "suite scenes rendered", "times": times}
    from conformance.registry import all_cases
    from conformance.running.oracle_clock import OracleClock, TimedOracle
    clock = OracleClock.local()
    timed = TimedOracle(oracle, clock)
    for case in all_cases():
        if case.oracle != name:
            continue
        clock.reset()
        try:
            case.run(timed)
        except Exception:           # noqa: BLE001 - a refusal or a failure: its time counts
            pass
        times[case.key] = clock.oracle_seconds()
    return {"what": "cases run, time inside the oracle", "times": times}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("oracles", nargs="*")
    parser.add_argument("--json", type=Path)
    parser.add_argument("--one", help=argparse.SUPPRESS)       # the child process's oracle
    args = parser.parse_args()
    if args.one:
        print(json.dumps(measure(args.one)))
        return 0
    from oracles import ORACLES
    found = {}
    for name in args.oracles or list(ORACLES):
        environment = {**os.environ, "MESA_SHADER_CACHE_DISABLE": "true",
                       "PYTHONPATH": str(ROOT)}
        done = subprocess.run([sys.executable, __file__, "--one", name], capture_output=True,
                              text=True, env=environment, cwd=ROOT)
        if done.returncode != 0:
            print(f"{name}: failed: {done.stderr.strip()[-300:]}")
            continue
        found[name] = result = json.loads(done.stdout.strip().splitlines()[-1])
        times = result["times"]
        if not times:
            print(f"{name}: {result['what']}")
            continue
        slowest = max(times, key=times.get)
        print(f"{name:<9} {result['what']}: {len(times)}, slowest {times[slowest]:.3f} s "
              f"({slowest}), median {statistics.median(times.values()):.4f} s")
    if args.json:
        args.json.write_text(json.dumps(found, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
