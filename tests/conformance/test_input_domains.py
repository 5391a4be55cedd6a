"""The input domains of docs/input-domains.md against the cases' ``covers`` (conformance.domains):
every region of every ID is reached by a case of that ID but the ones marked as gaps, which no
case reaches, and no case names a region the page does not list."""
from __future__ import annotations

from conformance.catalogue import ALGORITHMS, BEYOND_COURSE
from conformance.domains import DOCUMENT, FEATURES, read_regions, uncovered, unknown
from conformance.registry import all_cases
from conformance.scenes import features, suite

TEXT = DOCUMENT.read_text()
REGIONS = read_regions(TEXT)
GAPS = {algorithm: names for algorithm, names in read_regions(TEXT, gaps=True).items() if names}


def test_read_regions_every_algorithm_has_a_section():
    assert sorted(set(ALGORITHMS) | set(BEYOND_COURSE) | {FEATURES}) == sorted(REGIONS)


def test_uncovered_only_the_marked_gaps():
    assert uncovered(REGIONS, all_cases()) == GAPS


def test_unknown_names_none():
    assert unknown(REGIONS, all_cases()) == {}


def test_features_every_scene_feature_listed():
    vocabulary = set(REGIONS[FEATURES])
    found = {name for scene in suite() for name in features(scene)}
    assert found - vocabulary == set()


def test_read_regions_no_region_twice_in_a_section():
    assert {a: names for a, names in REGIONS.items() if len(names) != len(set(names))} == {}
