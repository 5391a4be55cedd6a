"""Clipping (CLIP): points, segments and polygons against a closed window (xmin, ymin, xmax, ymax).

One algorithm a file: ``point`` (CLIP-01), ``cohen_sutherland`` (CLIP-02, CLIP-03),
``liang_barsky`` (CLIP-04), ``sutherland_hodgman`` (CLIP-05).
"""
from reference_impl.clip.cohen_sutherland import (
                                                  ABOVE,
                                                  BELOW,
                                                  LEFT,
                                                  RIGHT,
                                                  Z_ABOVE,
                                                  Z_BELOW,
                                                  cohen_sutherland,
                                                  cohen_sutherland_3d,
                                                  cohen_sutherland_simple,
                                                  outcode,
                                                  outcode_3d,
)
from reference_impl.clip.liang_barsky import liang_barsky, liang_barsky_simple
from reference_impl.clip.point import point_in_window
from reference_impl.clip.sutherland_hodgman import boundary_bridges, sutherland_hodgman

__all__ = ["ABOVE", "BELOW", "LEFT", "RIGHT", "Z_ABOVE", "Z_BELOW",
           "boundary_bridges", "cohen_sutherland", "cohen_sutherland_3d",
           "cohen_sutherland_simple", "liang_barsky", "liang_barsky_simple", "outcode",
           "outcode_3d", "point_in_window", "sutherland_hodgman"]
