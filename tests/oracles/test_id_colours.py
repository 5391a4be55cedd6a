"""The id <-> colour encoding of the GL-based adapters (oracles/id_colours.py)."""
from __future__ import annotations

import numpy as np

from oracles.id_colours import id_to_rgb, rgb_to_id


def test_id_to_rgb_literal():
    assert id_to_rgb(0) == (1, 0, 0)
    assert id_to_rgb(255) == (0, 1, 0)
    assert id_to_rgb(2 ** 24 - 2) == (255, 255, 255)


def test_rgb_to_id_round_trip():
    ids = [0, 1, 254, 255, 65535, 2 ** 24 - 2]
    rgb = np.array([id_to_rgb(i) for i in ids]).astype(np.uint8)
    assert rgb_to_id(rgb).tolist() == ids


def test_rgb_to_id_black_is_background():
    assert rgb_to_id(np.zeros((1, 3), np.uint8)).tolist() == [-1]


def test_rgb_to_id_ignores_alpha():
    rgba = np.array([[[2, 1, 0, 255], [0, 0, 0, 0]]], np.uint8)
    assert rgb_to_id(rgba).tolist() == [[257, -1]]
