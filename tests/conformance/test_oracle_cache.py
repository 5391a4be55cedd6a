"""The oracle cache: a hit only when every part of the key matches, a miss when one byte of any
part changes, damaged entries healed, refusals kept, live objects passed through."""
from __future__ import annotations

import dataclasses
import importlib
import json
import sys
from fractions import Fraction

import numpy as np
import pytest

from conformance.running import oracle_cache
from conformance.running.oracle_cache import (
    CachedOracle,
    OracleCache,
    Uncacheable,
    adapter_digest,
    data_digest,
    platform_digest,
)
from conformance.scenes import scene
from oracles.base import NotSupported

ADAPTER_SOURCE = '''
from oracles.traversal import walk

class CountingAdapter:
    """Counts the calls it really makes: a hit is a call it did not see."""
    name = "counting"
    calls = 0

    def available(self):
        return True, "counting 1.0"

    def area(self, vertices, scale=1.0):
        type(self).calls += 1
        return float(abs(vertices[:, 0] @ vertices[:, 1])) * scale

    def image(self, size):
        type(self).calls += 1
        return np.ones((size, size))

    def refuse(self, what):
        type(self).calls += 1
        raise NotSupported(f"no {what} here")

    def live(self):
        type(self).calls += 1
        return lambda: None

import numpy as np
from oracles.base import NotSupported
'''


@pytest.fixture
def adapter_module(tmp_path, monkeypatch):
    """A throw-away adapter module on sys.path: tests edit its source."""
    folder = tmp_path / "adapters"
    folder.mkdir()
    (folder / "counting_adapter.py").write_text(ADAPTER_SOURCE)
    monkeypatch.syspath_prepend(str(folder))
    module = importlib.import_module("counting_adapter")
    yield module
    sys.modules.pop("counting_adapter", None)


def _cached(module, folder, version="counting 1.0"):
    adapter = module.CountingAdapter()
    return CachedOracle(adapter, OracleCache(folder), version=version), adapter


VERTICES = np.array([[0.0, 1.0], [2.0, 3.0]])


def test_cached_oracle_second_call_is_a_hit(adapter_module, tmp_path):
    oracle, adapter = _cached(adapter_module, tmp_path / "cache")
    first = oracle.area(VERTICES)
    again, _ = _cached(adapter_module, tmp_path / "cache")      # another process, same keys
    assert again.area(VERTICES) == first == 6.0
    assert type(adapter).calls == 1
    assert again.counts() == {"hits": 1, "misses": 0}


def test_cached_oracle_one_byte_of_the_arguments_is_a_miss(adapter_module, tmp_path):
    oracle, adapter = _cached(adapter_module, tmp_path / "cache")
    oracle.area(VERTICES)
    changed = VERTICES.copy()
    changed.view(np.uint8)[0] ^= 1                      # one byte of one float
    oracle.area(changed)
    oracle.area(VERTICES, scale=2.0)                    # a case parameter
    assert oracle.counts() == {"hits": 0, "misses": 3}


def test_data_digest_one_byte_of_a_scene_file_changes_it():
    """The scene's content, the texture image its file names included."""
    textured = scene("gl_texture_nearest")
    texture = next(m.texture for m in textured.materials.values() if m.texture is not None)
    image = texture.image.copy()
    image.view(np.uint8).flat[0] ^= 1
    changed = dataclasses.replace(textured, materials={
        name: dataclasses.replace(m, texture=dataclasses.replace(m.texture, image=image))
        if m.texture is texture else m for name, m in textured.materials.items()})
    assert data_digest(changed) != data_digest(textured)
    assert data_digest(scene("gl_texture_nearest")) == data_digest(textured)


def test_cached_oracle_one_byte_of_the_adapter_source_is_a_miss(adapter_module, tmp_path):
    oracle, _ = _cached(adapter_module, tmp_path / "cache")
    oracle.area(VERTICES)
    path = tmp_path / "adapters" / "counting_adapter.py"
    path.write_text(ADAPTER_SOURCE.replace("Counts the calls", "Counts the Calls"))
    edited, _ = _cached(adapter_module, tmp_path / "cache")
    edited.area(VERTICES)
    assert edited.counts() == {"hits": 0, "misses": 1}


def test_adapter_digest_follows_project_imports():
    closure = set(oracle_cache._project_closure("oracles.pyrender_oracle"))
    assert {"oracles.pyrender_oracle", "oracles.traversal", "oracles.id_colours",
            "oracles.projections", "oracles.float32_reach", "reference_impl.framebuffer",
            "reference_impl.scene.model"} <= closure
    assert not any(name.startswith("reference_impl.pipeline") for name in closure)


def test_adapter_digest_without_a_source_file_is_uncacheable():
    with pytest.raises(Uncacheable, match="builtins"):
        adapter_digest("builtins")


def test_cached_oracle_one_byte_of_the_version_is_a_miss(adapter_module, tmp_path):
    oracle, _ = _cached(adapter_module, tmp_path / "cache")
    oracle.area(VERTICES)
    upgraded, _ = _cached(adapter_module, tmp_path / "cache", version="counting 1.1")
    upgraded.area(VERTICES)
    assert upgraded.counts() == {"hits": 0, "misses": 1}


def test_cached_oracle_one_byte_of_a_platform_library_is_a_miss(adapter_module, tmp_path,
                                                                monkeypatch):
    library = tmp_path / "libOSMesa.so.8"
    library.write_bytes(b"mesa 22.3.6")
    monkeypatch.setattr(oracle_cache, "_platform_libraries", lambda: (library,))
    oracle, _ = _cached(adapter_module, tmp_path / "cache")
    oracle.area(VERTICES)
    before = platform_digest()
    library.write_bytes(b"mesa 22.3.7")
    stat = library.stat()
    monkeypatch.setattr(oracle_cache, "_platform_libraries", lambda: (library,))
    import os
    os.utime(library, ns=(stat.st_atime_ns, stat.st_mtime_ns + 1))
    assert platform_digest() != before
    upgraded, _ = _cached(adapter_module, tmp_path / "cache")
    upgraded.area(VERTICES)
    assert upgraded.counts() == {"hits": 0, "misses": 1}


def test_oracle_cache_damaged_entry_is_recomputed_and_healed(adapter_module, tmp_path):
    oracle, adapter = _cached(adapter_module, tmp_path / "cache")
    oracle.image(300)                                   # large: an entry of its own
    (entry,) = (tmp_path / "cache").glob("*/*.entry")
    blob = bytearray(entry.read_bytes())
    blob[-1] ^= 0xFF
    entry.write_bytes(bytes(blob))
    again, _ = _cached(adapter_module, tmp_path / "cache")
    assert again.image(300).shape == (300, 300)
    assert again.counts() == {"hits": 0, "misses": 1}
    healed, _ = _cached(adapter_module, tmp_path / "cache")
    healed.image(300)
    assert healed.counts() == {"hits": 1, "misses": 0}
    assert type(adapter).calls == 2


def test_cached_oracle_keeps_a_refusal_with_its_message(adapter_module, tmp_path):
    oracle, adapter = _cached(adapter_module, tmp_path / "cache")
    for _ in range(2):
        with pytest.raises(NotSupported, match="no spot light here"):
            oracle.refuse("spot light")
    assert type(adapter).calls == 1


def test_cached_oracle_passes_live_objects_through(adapter_module, tmp_path):
    oracle, adapter = _cached(adapter_module, tmp_path / "cache")
    oracle.live()
    oracle.live()                                       # an answer that does not pickle
    oracle.area(VERTICES, scale=Fraction(1))            # an argument that is not plain data
    assert type(adapter).calls == 3
    assert oracle.counts() == {"hits": 0, "misses": 2}


def test_cached_oracle_group_keeps_small_answers_together(adapter_module, tmp_path):
    oracle, adapter = _cached(adapter_module, tmp_path / "cache")
    oracle.begin("case-a")
    for scale in range(50):
        oracle.area(VERTICES, scale=float(scale))
    oracle.image(300)
    oracle.end()
    assert len(list((tmp_path / "cache").glob("*/*.entry"))) == 2     # the group, the image
    other, _ = _cached(adapter_module, tmp_path / "cache")
    other.begin("case-b")                               # another case: the render is shared
    other.image(300)
    other.area(VERTICES, scale=1.0)
    assert other.counts() == {"hits": 1, "misses": 1}
    other.begin("case-a")
    assert [other.area(VERTICES, scale=float(s)) for s in (3, 7)] == [18.0, 42.0]
    assert other.counts() == {"hits": 2, "misses": 0}


def test_oracle_cache_trim_removes_least_recently_used(adapter_module, tmp_path):
    cache = OracleCache(tmp_path / "cache", max_bytes=0)
    for number in range(3):
        cache.write({"call": str(number)}, {"answer": np.zeros(1000)})
    assert cache.trim() > 0
    assert not list((tmp_path / "cache").glob("*/*.entry"))


def test_cache_dir_environment(monkeypatch, tmp_path):
    monkeypatch.setenv(oracle_cache.ENVIRONMENT, "off")
    assert oracle_cache.cache_dir() is None
    monkeypatch.setenv(oracle_cache.ENVIRONMENT, str(tmp_path))
    assert oracle_cache.cache_dir() == tmp_path
    monkeypatch.delenv(oracle_cache.ENVIRONMENT)
    assert oracle_cache.cache_dir() == oracle_cache.DEFAULT_DIR


@pytest.mark.xdist_group(__name__)
def test_run_all_second_run_reads_the_cache_with_the_same_results(tmp_path):
    """Two runs of a few real cases: the second's oracle answers all come from the cache, and
    every status and value is the first's; without the cache, no record says it used one."""
    from conformance.running.runner import run_all
    chosen = {"aa-01-skimage-box-supersampling-against-downscale-local-mean",
              "aa-02-shapely-adaptive-pattern-against-exact-coverage"}
    runs = [run_all(tmp_path / f"run{n}", case_keys=chosen, progress=lambda *a: None,
                    oracle_cache=tmp_path / "cache") for n in (1, 2)]
    uncached = run_all(tmp_path / "run3", case_keys=chosen, progress=lambda *a: None)
    first, second, third = ({c["key"]: c for c in run["cases"]} for run in (*runs, uncached))
    assert set(first) == chosen
    assert {c["oracle_cache"] for c in first.values()} <= {"miss", "partial"}
    assert {c["oracle_cache"] for c in second.values()} == {"hit"}
    assert not any("oracle_cache" in c for c in third.values())
    for key in chosen:
        assert (second[key]["status"], json.dumps(second[key]["metrics"])) == \
            (first[key]["status"], json.dumps(first[key]["metrics"])) == \
            (third[key]["status"], json.dumps(third[key]["metrics"]))


def test_cached_oracle_version_read_from_available_matches_the_workers(adapter_module,
                                                                       tmp_path):
    """pytest's cases (no version given: read from ``available()``) and the run's workers (its
    reason passed) key an answer alike, so either finds what the other computed."""
    tests_side = CachedOracle(adapter_module.CountingAdapter(), OracleCache(tmp_path))
    tests_side.area(VERTICES)
    workers_side, _ = _cached(adapter_module, tmp_path, version="counting 1.0")
    workers_side.area(VERTICES)
    assert workers_side.counts() == {"hits": 1, "misses": 0}
