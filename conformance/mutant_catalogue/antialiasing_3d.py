"""A mutant of antialiasing beside the 2D catalogue's (rasterisation_2d.py), killed by the 3D
case against Mitsuba too: the pixel square of the exact area of a width-1 line (AA-04). The 2D
catalogue's AA-01 and AA-04 mutants are killed by the 3D cases as well (measured)."""
from conformance.mutants import Mutant

AL = "reference_impl/raster/antialiased_lines.py"
MUTANTS = [
    Mutant("AA-04-pixel-square-too-small", "AA-04", AL,
           "polygons, count = clip_convex_polygon(polygons, count, normals, np.full(len(rr), 0.5))",
           "polygons, count = clip_convex_polygon(polygons, count, normals, np.full(len(rr), 0.45))",
           "the band clipped to a pixel square of side 0.9 instead of 1"),
]
