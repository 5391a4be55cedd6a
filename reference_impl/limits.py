"""Every resource and range limit of the reference, stated once, each with its justification.

The loader and the pipeline check these *before* the work they bound (before reading a file,
before allocating a framebuffer, before rasterising), and every refusal names the limit, e.g.::

    big.toml: the file is 20.0 MiB, over MAX_SCENE_FILE_BYTES (16 MiB)

Measurements were taken on the project's 2-core development machine (numpy 2, Python 3.11);
``tests/hostile/`` runs inputs at and beyond each limit under a 2 GB address-space cap.
"""
from __future__ import annotations

import numpy as np

MiB = 1 << 20

# --- Files -----------------------------------------------------------------------------------

# A scene file is read whole and parsed by tomllib or json. Measured: a 6.9 MiB TOML file of
# vertices parses in 4.6 s (tomllib is pure Python) and a 7.9 MiB JSON file loads and validates
# in 1.8 s with 73 MiB of memory (about 9 bytes per byte of text). 16 MiB therefore stays under
# about 15 s and 150 MiB; the largest scene of scenes/ is 1.4 KiB. Bigger meshes belong in a
# mesh file.
MAX_SCENE_FILE_BYTES = 16 * MiB

# A mesh file is read whole (bytes) and parsed by trimesh. Measured: trimesh needs about twice
# the file's size (a 3 GiB file took 6.2 GB before its error), and a 64 MiB OBJ parses in a few
# seconds; the render of what it holds is bounded separately (MAX_RENDER_BYTES).
MAX_MESH_FILE_BYTES = 64 * MiB

# A texture image file (SHADE-04) is read whole, then decoded; its side is at most 4096 pixels
# (reference_impl.scene.appearance.MAX_TEXTURE_SIDE, checked from the header before decoding),
# and a raw PPM of 4096 x 4096 x 3 bytes is 48 MiB: 64 MiB holds it with its header.
MAX_TEXTURE_FILE_BYTES = 64 * MiB

# Mesh formats read: those trimesh parses from bytes alone (glTF with external buffers would
# need other files, which the confinement to the scene's folder forbids).
MESH_FILE_SUFFIXES = (".obj", ".off", ".ply", ".stl", ".glb")

# --- Scene graph -----------------------------------------------------------------------------

# The loader and every traversal are iterative (no recursion), linear in the number of nodes:
# measured, a 10,000-deep chain loads in about 0.3 s. 100,000 nodes bound the loader to a few
# seconds whatever their shape.
MAX_NODES = 100_000

# Drawable occurrences of a mesh once instances are expanded (the graph is a DAG: a chain of
# nodes each instancing the previous one twice doubles them at every link). Measured: 16,383 cube
# occurrences take the reference 3.5 s at 64x64 (0.2 ms each), 8,000 single triangles 5.4 s with
# flat shading (0.7 ms each): 100,000 bound the traversal and lighting to about 20 s of cubes.
MAX_INSTANCES = 100_000

# --- Memory and work of one render -----------------------------------------------------------

# Measured peak memory of the reference render (tracemalloc), by what a pixel and a triangle
# cost. A pixel: 64 bytes flat or unlit, 78 with Phong shading (a 2048 x 2048 image fully covered;
# pixels shaded one by one go in chunks, pipeline.PIXELS_PER_CHUNK). A triangle instance: 100
# bytes flat (an icosphere of 1,310,720 faces), 909 with Gouraud, Phong or a texture (its corner
# values ride through projection and clipping). A transparent surface keeps every fragment of
# its layer: four transparent panes over a 2048 x 2048 image peaked at 1,109 bytes a pixel, that
# is 261 a pixel and a layer (the instances are counted as layers: a self-overlapping one has
# more). All rounded up.
BYTES_PER_PIXEL = 80
BYTES_PER_LAYER = 300
BYTES_PER_TRIANGLE = 110
BYTES_PER_SMOOTH_TRIANGLE = 950

# The estimate of :func:`render_bytes` may not exceed this. 1 GiB leaves room, under a 2 GB cap,
# for Python, numpy, the comparison metrics and an oracle; it allows e.g. a 3072 x 3072 flat
# image, or 9 million flat triangle instances, or 1.1 million smooth ones. (An 8192 x 8192 image,
# allowed once, needed 16.6 GB.)
MAX_RENDER_BYTES = 1 << 30

# Candidate pixels the Z-buffer tests: the sum over visible triangles of their pixel bounding
# boxes, known after projection and before rasterising. Measured at about 25 million candidates
# a second; 4e8 bound the rasterisation to about 20 s (many large overlapping triangles).
MAX_FRAGMENTS = 400_000_000

# --- Coordinates -----------------------------------------------------------------------------

# An absolute bound on every coordinate in the file and in world space: products of two such
# numbers (norms, cross products, the viewing and projection transforms) stay far below the
# largest double (1.8e308), so no stage can overflow. The one coordinate limit of the reference:
# the 2D algorithms' bounds below are derived from it (or, for clipping, from the same overflow
# argument), each with the reason an algorithm needs it.
MAX_COORDINATE = 1e100

# Significant bits of a float64 (numpy's nmant, 52 stored, and the implicit leading bit): every
# integer of magnitude at most 2**53 is a double exactly, 2**53 + 1 is not.
EXACT_INTEGER_BITS = int(np.finfo(np.float64).nmant) + 1

# Integer pixel coordinates (LINE-01..03, CIRC-01, CIRC-02: the cartesian equation, Bresenham,
# the midpoint circle and ellipse, the segment requirements). They are exact integers, and an
# integral float beyond 2**53 no longer says which integer it is; within it the integer
# arithmetic is exact and so is the batch line's float64 closed form (reference_impl/raster/
# lines.py says why). MAX_COORDINATE tightened to 2**53 (an int, compared exactly with int64 and
# Python ints); the refusals say "2**53".
MAX_INTEGER_COORDINATE = min(int(MAX_COORDINATE), 2 ** EXACT_INTEGER_BITS)

# Coordinates whose differences must stay exact (FILL-01..05: the point-in-polygon tools and the
# scan-line fill decide the limit cases, a pixel centre exactly on an edge, by exact arithmetic on
# differences) or whose pixel fraction must survive (AA-04..06: antialiased line end points, taken
# relative to their integer pixel): half of MAX_INTEGER_COORDINATE, 2**52, so that a difference of
# two coordinates stays within 2**53 and a coordinate's doubles are at most 1 apart. A float;
# the refusals say "2**52".
MAX_EXACT_COORDINATE = MAX_INTEGER_COORDINATE / 2

# The clipping algorithms (CLIP-01, 02, 04, 05) only subtract coordinates (x1 - x0, xmax - x) and
# scale a difference by a parameter t in [0, 1], never multiply two coordinates: the bound is the
# same overflow argument as MAX_COORDINATE's, applied to differences, so that every difference
# (at most twice the bound) stays finite below the largest double (1.8e308). It is looser than
# MAX_COORDINATE on purpose: the far-segment checks of CLIP-02 and CLIP-04 (conformance/cases/
# clipping.py, far_segments) clip end points up to 2e100 away from the window, and the refusal
# names the value ("must not exceed 1e+300").
MAX_CLIP_COORDINATE = 1e300

# Exactness. A corner of a triangle is carried to clip space by a 4x4 product, and a triangle
# reaching outside the guard band is cut by up to six planes (homogeneous clipping). In float64
# (unit roundoff EPSILON = 2**-53) the product is exact to a few units in the last place of its
# largest term, and each crossing ``v_i + t (v_j - v_i)`` to a few units of the largest
# coordinate of the inside corner and the crossing: a triangle at 1e20 from a camera 3 units
# away is off by about 1e4 in clip space, thousands of pixels, and once lost half its pixels
# without a word. The pipeline bounds, for every triangle it rasterises, the rounding error of
# its projected corners in pixels (reference_impl.clip.homogeneous.clip_with_rounding),
#
#     error_px = (TRANSFORM_ULPS * EPSILON * T + CLIP_STEP_ULPS * EPSILON * sum_k C_k)
#                / w_min * max(width, height) / 2,
#
# with T the largest term of a corner's product with ndc_from_world (carried to the crossings
# with weights t and 1 - t), C_k the largest coordinate of the triangle left by the k-th cut,
# and w_min its smallest w. It refuses the scene when error_px exceeds PRECISION_PX: inside
# that range every projected corner is within PRECISION_PX of its exact position, the tolerance
# under which the comparison metrics already treat a pixel centre as on an edge
# (conformance.judging.metrics.EDGE_EPSILON_PX). For a 64 x 64 orthographic view of half-height 1, a
# triangle reaching 5e10 from the view is inside, 6e10 outside (tests/reference_impl/test_limits);
# without the check the same triangle at 1e16 silently loses pixels.
EPSILON = float(np.finfo(np.float64).eps) / 2
TRANSFORM_ULPS = 4
PRECISION_PX = 1.0 / 256.0

# --- Messages --------------------------------------------------------------------------------

# One error line at most this long (the middle is cut): a 200 KB value printed whole helps
# nobody, and an 80-column terminal shows the start and the end.
MAX_MESSAGE_CHARS = 400


def render_bytes(width: int, height: int, triangles: int, smooth: int = 0,
                 layers: int = 0) -> int:
    """Estimated peak memory of the reference render of ``triangles`` triangle instances, of
    which ``smooth`` are Gouraud, Phong or textured, with ``layers`` transparent instances.

    >>> render_bytes(1024, 1024, 12) // MiB
    80
    >>> render_bytes(1024, 1024, 12, layers=2) // MiB
    680
    """
    return ((BYTES_PER_PIXEL + BYTES_PER_LAYER * layers) * width * height
            + BYTES_PER_TRIANGLE * triangles + (BYTES_PER_SMOOTH_TRIANGLE - BYTES_PER_TRIANGLE)
            * smooth)


def budget_error(width: int, height: int, triangles: int, smooth: int = 0,
                 layers: int = 0) -> str | None:
    """Why a render of this size is refused (naming MAX_RENDER_BYTES), or None when it fits.

    >>> budget_error(64, 48, 12) is None
    True
    >>> budget_error(8192, 8192, 12)[:42]
    'an image of 8192 x 8192 pixels with 12 tri'
    """
    need = render_bytes(width, height, triangles, smooth, layers)
    if need <= MAX_RENDER_BYTES:
        return None
    return (f"an image of {width} x {height} pixels with {triangles:,} triangle instances "
            f"({smooth:,} smooth, {layers} transparent layers) needs about {need / MiB:,.0f} MiB, "
            f"over MAX_RENDER_BYTES ({MAX_RENDER_BYTES // MiB} MiB: {BYTES_PER_PIXEL} B a pixel "
            f"+ {BYTES_PER_LAYER} B a pixel a layer + {BYTES_PER_TRIANGLE} B a triangle, "
            f"{BYTES_PER_SMOOTH_TRIANGLE} B a smooth one)")
