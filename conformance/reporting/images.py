"""Turning measured arrays into pictures for the report: colour, masks, depth, pixel sets.

PNG encoding is done here with zlib (a few lines), so that the harness needs no imaging package.
"""
from __future__ import annotations

import struct
import zlib

import numpy as np

from conformance.inputs.clipping import window_polygon
from reference_impl.geometry.polygon import even_odd_inside

BACKGROUND_DEPTH = (0.10, 0.12, 0.25)   # where depth is inf or NaN: nothing was hit


def encode_png(rgb8: np.ndarray) -> bytes:
    """PNG bytes of an HxWx3 uint8 image."""
    height, width, _ = rgb8.shape
    raw = np.concatenate([np.zeros((height, 1), np.uint8), rgb8.reshape(height, -1)], axis=1)

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
            + chunk(b"IDAT", zlib.compress(raw.tobytes(), 6)) + chunk(b"IEND", b""))


def depth_to_rgb(depth: np.ndarray, near: float | None = None, far: float | None = None):
    """Near is bright, far is dark; pixels with no hit get BACKGROUND_DEPTH."""
    hit = np.isfinite(depth)
    rgb = np.empty(depth.shape + (3,), np.float32)
    rgb[:] = BACKGROUND_DEPTH
    if hit.any():
        lo = np.min(depth[hit]) if near is None else near
        hi = np.max(depth[hit]) if far is None else far
        grey = 1.0 - (depth[hit] - lo) / max(hi - lo, 1e-12) * 0.85
        rgb[hit] = np.clip(grey, 0, 1)[:, None]
    return rgb


def signed_to_rgb(difference: np.ndarray, scale: float | None = None) -> np.ndarray:
    """Diverging map of a signed HxW difference: red positive, blue negative, white zero.

    ``scale`` maps to full colour; without it the map is scaled to its own largest value,
    which makes any difference look large: pass a fixed scale (and state it) for a map that
    people compare (:func:`difference_to_rgb`).
    """
    finite = np.where(np.isfinite(difference), difference, 0.0)
    scale = scale or max(float(np.max(np.abs(finite))), 1e-12)
    t = np.clip(finite / scale, -1, 1)
    rgb = np.ones(difference.shape + (3,), np.float32)
    rgb[..., 1] -= np.abs(t)
    rgb[..., 2] -= np.clip(t, 0, 1)
    rgb[..., 0] -= np.clip(-t, 0, 1)
    return rgb


# The fixed scale of the colour difference map (``comparison_images``' "difference"): eight 8-bit
# steps. Fixed, so that two cases' maps read alike and a tiny difference looks tiny: half a step
# is a tint of 1/16, one step 1/8; the lit cases' tolerance (a few steps) is clearly coloured and
# anything past eight steps saturates. An auto-scaled map would show a 0.5/255 difference as
# loudly as a wrong colour.
DIFFERENCE_SCALE = 8 / 255
BAR_ROWS = 6                 # height of the colour bar under a map, in the map's pixels


def with_colour_bar(rgb: np.ndarray) -> np.ndarray:
    """``rgb`` (a :func:`signed_to_rgb` map) with its colour bar below: a gap row, then the map of
    -scale (left) to +scale (right), with black ticks at both ends and at zero.

    >>> with_colour_bar(signed_to_rgb(np.zeros((4, 9)), 1.0)).shape
    (11, 9, 3)
    """
    width = rgb.shape[1]
    ramp = np.linspace(-1.0, 1.0, width)[None, :].repeat(BAR_ROWS, axis=0)
    bar = signed_to_rgb(ramp, 1.0)
    for column in (0, width // 2, width - 1):
        bar[:2, column] = 0.0
    gap = np.full((1, width, 3), 0.5, np.float32)
    return np.concatenate([rgb, gap, bar], axis=0)


def flip_to_rgb(error: np.ndarray) -> np.ndarray:
    """FLIP's error map (HxW, on its fixed scale 0 to 1) in the magma colours FLIP's own maps use,
    with its colour bar below: 0 (left, black) to 1 (right), ticks at both ends and at 0.5.

    >>> flip_to_rgb(np.zeros((4, 9))).shape
    (11, 9, 3)
    """
    width = error.shape[1]
    bar = np.repeat(error_colours(np.linspace(0.0, 1.0, width))[None], BAR_ROWS, axis=0)
    for column in (0, width // 2, width - 1):
        bar[:2, column] = 0.5
    gap = np.full((1, width, 3), 0.5, np.float32)
    return np.concatenate([error_colours(error), gap, bar], axis=0)


def error_colours(values: np.ndarray) -> np.ndarray:
    """Values in [0, 1] as RGB: matplotlib's magma (the map FLIP's own pictures use) where
    matplotlib is installed (it comes with pyvista), else grey levels.

    >>> [round(float(v), 3) for v in error_colours(np.array([0.0]))[0]]
    [0.001, 0.0, 0.014]
    """
    values = np.clip(np.nan_to_num(np.asarray(values, np.float64)), 0, 1)
    try:
        from matplotlib import colormaps
    except ImportError:
        return np.repeat(values[..., None], 3, axis=-1).astype(np.float32)
    return colormaps["magma"](values)[..., :3].astype(np.float32)


def difference_to_rgb(reference: np.ndarray, oracle: np.ndarray,
                      scale: float = DIFFERENCE_SCALE) -> np.ndarray:
    """Signed colour difference oracle - reference (mean of R, G, B) on the fixed ``scale``, with
    its colour bar: red where the oracle is brighter, blue where darker, white equal.

    >>> rgb = difference_to_rgb(np.zeros((2, 8, 3)), np.full((2, 8, 3), 0.5 / 255))
    >>> [round(float(v), 4) for v in rgb[0, 0]]      # half a step: a faint pink, not a disc
    [1.0, 0.9375, 0.9375]
    """
    difference = (np.asarray(oracle, float) - np.asarray(reference, float)).mean(axis=-1)
    return with_colour_bar(signed_to_rgb(difference, scale))


def pixel_sets_to_rgb(shape: tuple[int, int], reference, oracle) -> np.ndarray:
    """Two pixel sets ``(rr, cc)`` on one grid: both white, reference only red, oracle only cyan.

    Indices outside ``shape`` are dropped. Useful for every exact rasteriser comparison.
    """
    def mask(rr_cc):
        rr, cc = (np.asarray(a, int) for a in rr_cc)
        keep = (rr >= 0) & (rr < shape[0]) & (cc >= 0) & (cc < shape[1])
        m = np.zeros(shape, bool)
        m[rr[keep], cc[keep]] = True
        return m
    ref, ora = mask(reference), mask(oracle)
    rgb = np.zeros(shape + (3,), np.float32)
    rgb[ref & ora] = 1.0
    rgb[ref & ~ora] = (1.0, 0.2, 0.2)
    rgb[~ref & ora] = (0.2, 0.9, 0.9)
    return rgb


def to_rgb8(image: np.ndarray) -> np.ndarray:
    """Any image an Outcome may carry, as HxWx3 uint8.

    bool HxW: white on black. float HxW with inf or NaN: a depth map. Other float HxW: grey
    in [0, 1]. float HxWx3: colour in [0, 1] (clipped).
    """
    image = np.asarray(image)
    if image.dtype == bool:
        image = image.astype(np.float32)
    elif image.ndim == 2 and not np.all(np.isfinite(image)):
        image = depth_to_rgb(image)
    if image.ndim == 2:
        image = np.repeat(image[..., None], 3, axis=2)
    if image.shape[-1] == 4:
        image = image[..., :3]
    if image.dtype == np.uint8:
        return image
    return (np.clip(np.nan_to_num(image.astype(np.float64)), 0, 1) * 255 + 0.5).astype(np.uint8)


def magnify(rgb8: np.ndarray, min_size: int = 256) -> np.ndarray:
    """Nearest-neighbour enlargement of small images so that single pixels stay visible."""
    factor = max(1, min_size // max(rgb8.shape[:2]))
    return rgb8.repeat(factor, axis=0).repeat(factor, axis=1) if factor > 1 else rgb8


# ----------------------------------------------------------------------------------------------
# The 2D cases' own drawings: plane geometry on a pixel grid, two sides' pixel sets side by side
# ----------------------------------------------------------------------------------------------
# The eight directions of the LINE pictures' fan: even major and odd minor extent, so that every
# segment has an exact midpoint tie (one in each octant).
FAN_ENDS = ((30, 7), (7, 30), (-30, 7), (-7, 30), (30, -7), (7, -30), (-30, -7), (-7, -30))
WINDOW_COLOUR = (1.0, 0.85, 0.2)          # the clip window's outline: yellow
BRIDGE_COLOUR = (1.0, 0.2, 0.2)           # a clipped polygon's bridge edges: red


def view_around(window, margin: float) -> tuple[float, float, float, float]:
    """The rectangle ``(x0, y0, x1, y1)`` a picture shows: the window grown by ``margin`` times
    its size on every side.

    >>> view_around((0.0, 0.0, 2.0, 1.0), 0.5)
    (-1.0, -0.5, 3.0, 1.5)
    """
    xmin, ymin, xmax, ymax = window
    w, h = xmax - xmin, ymax - ymin
    return xmin - margin * w, ymin - margin * h, xmax + margin * w, ymax + margin * h


def to_pixels(points, view, size: int) -> tuple[np.ndarray, np.ndarray]:
    """Plane points (x, y) as pixel indices ``(rr, cc)`` of a ``size x size`` grid over
    ``view``, y up (row 0 at the top); indices beyond the grid are kept (callers drop them).

    >>> [a.tolist() for a in to_pixels([(0.1, 0.1), (0.9, 0.6)], (0.0, 0.0, 1.0, 1.0), 4)]
    [[3, 1], [0, 3]]
    """
    x0, y0, x1, y1 = view
    points = np.asarray(points, float).reshape(-1, 2)
    cc = np.floor((points[:, 0] - x0) / (x1 - x0) * size).astype(np.intp)
    rr = size - 1 - np.floor((points[:, 1] - y0) / (y1 - y0) * size).astype(np.intp)
    return rr, cc


def segment_pixels(p0, p1, view, size: int,
                   samples: int = 400) -> tuple[np.ndarray, np.ndarray]:
    """The pixels ``(rr, cc)`` of segments ``p0[i]``-``p1[i]`` sampled at ``samples`` points
    each (enough for the pictures' 128 to 256 pixels).

    >>> rr, cc = segment_pixels([(0.1, 0.1)], [(0.9, 0.1)], (0.0, 0.0, 1.0, 1.0), 4, samples=4)
    >>> rr.tolist(), cc.tolist()
    ([3, 3, 3, 3], [0, 1, 2, 3])
    """
    t = np.linspace(0, 1, samples)[:, None, None]
    points = (np.asarray(p0)[None] * (1 - t) + np.asarray(p1)[None] * t).reshape(-1, 2)
    return to_pixels(points, view, size)


def _on_grid(rr, cc, size: int) -> tuple[np.ndarray, np.ndarray]:
    keep = (rr >= 0) & (rr < size) & (cc >= 0) & (cc < size)
    return rr[keep], cc[keep]


def polygon_mask(vertices, view, size: int) -> np.ndarray:
    """Which pixel centres of the ``size x size`` grid over ``view`` the polygon covers
    (even-odd rule, :func:`reference_impl.geometry.polygon.even_odd_inside`).

    >>> polygon_mask([(0, 0), (1, 0), (1, 0.5), (0, 0.5)], (0.0, 0.0, 1.0, 1.0), 2).tolist()
    [[False, False], [True, True]]
    """
    x0, y0, x1, y1 = view
    centres = (np.arange(size) + 0.5) / size
    px = x0 + centres[None, :] * (x1 - x0)
    py = y1 - centres[:, None] * (y1 - y0)
    return even_odd_inside(np.asarray(vertices, float).reshape(-1, 2), px, py)


def draw_window(rgb: np.ndarray, view, window) -> None:
    """Draw the window's outline on the square picture ``rgb`` (over ``view``), in yellow.

    >>> rgb = np.zeros((4, 4, 3), np.float32)
    >>> draw_window(rgb, (-0.5, -0.5, 1.5, 1.5), (0.0, 0.0, 1.0, 1.0))
    >>> rgb[..., 2].astype(bool).astype(int).tolist()    # the outline, blue 0.2
    [[0, 1, 1, 1], [0, 1, 0, 1], [0, 1, 1, 1], [0, 0, 0, 0]]
    """
    size = rgb.shape[0]
    corners = window_polygon(window)
    rr, cc = _on_grid(*segment_pixels(corners, np.roll(corners, -1, axis=0), view, size), size)
    rgb[rr, cc] = WINDOW_COLOUR


def polygon_tile(subject, clipped, window, size: int = 128, bridges=()) -> np.ndarray:
    """A clipped polygon's picture: the subject in grey, the clipped result in green, the window
    in yellow, the clipped polygon's bridge edges (``(i, j)`` pairs, edge ``i`` drawn) in red.

    >>> square = [(0, 0), (1, 0), (1, 1), (0, 1)]
    >>> polygon_tile(square, np.array(square, float), (0, 0, 1, 1), size=8).shape
    (8, 8, 3)
    """
    view = view_around(window, 0.6)
    rgb = np.zeros((size, size, 3), np.float32)
    rgb[polygon_mask(subject, view, size)] = 0.35
    if len(clipped) >= 3:
        rgb[polygon_mask(clipped, view, size)] = (0.2, 0.75, 0.3)
    draw_window(rgb, view, window)
    for i, _ in bridges:
        rr, cc = _on_grid(*segment_pixels(clipped[i][None], clipped[(i + 1) % len(clipped)][None],
                                          view, size), size)
        rgb[rr, cc] = BRIDGE_COLOUR
    return rgb


def mosaic(tiles, columns: int = 3) -> np.ndarray:
    """Tiles side by side, ``columns`` a row, the last row padded with black.

    >>> mosaic([np.ones((2, 2, 3))] * 4).shape
    (4, 6, 3)
    """
    tiles = list(tiles) + [np.zeros_like(tiles[0])] * (-len(tiles) % columns)
    rows = [np.concatenate(tiles[i:i + columns], axis=1) for i in range(0, len(tiles), columns)]
    return np.concatenate(rows, axis=0)


def clipped_segments_picture(p0, p1, reference, oracle, window, size: int = 256,
                             count: int = 60) -> np.ndarray:
    """The first ``count`` clipped pieces, reference versus oracle (both white, reference only
    red, oracle only cyan), over the original segments in dark grey and the window in yellow.

    ``reference`` and ``oracle`` hold, per segment, ``(q0, q1)`` or None (nothing kept).

    >>> ends = np.array([(0.2, 0.5)]), np.array([(0.8, 0.5)])
    >>> kept = [(ends[0][0], ends[1][0])]
    >>> clipped_segments_picture(*ends, kept, kept, (0, 0, 1, 1), size=8).shape
    (8, 8, 3)
    """
    view = view_around(window, 0.6)
    pieces: list[list[tuple[np.ndarray, np.ndarray]]] = [[], []]   # reference's, oracle's
    for side, results in enumerate((reference, oracle)):
        for result in results[:count]:
            if result is not None:
                pieces[side].append(segment_pixels(result[0][None], result[1][None], view, size))
    as_set = [tuple(np.concatenate(a) for a in zip(*found)) if found else (np.zeros(0, int),) * 2
              for found in pieces]
    rgb = pixel_sets_to_rgb((size, size), *as_set)
    rr, cc = _on_grid(*segment_pixels(p0[:count], p1[:count], view, size), size)
    background = rgb[rr, cc].sum(axis=1) == 0
    rgb[rr[background], cc[background]] = 0.3
    draw_window(rgb, view, window)
    return rgb


def concatenated_pixels(parts):
    """One ``(rr, cc)`` of several, scalars (skimage's zero-radius ellipse) included.

    >>> [a.tolist() for a in concatenated_pixels([([1, 2], [3, 4]), (5, 6)])]
    [[1, 2, 5], [3, 4, 6]]
    """
    return tuple(np.concatenate([np.atleast_1d(p[i]) for p in parts]) for i in (0, 1))


def rings_picture(draw_reference, draw_oracle, radii=(3, 8, 14, 21, 29)) -> np.ndarray:
    """Concentric circles about (32, 32) in a 64 x 64 grid, drawn by both sides
    (``draw(r, c, radius) -> (rr, cc)``), as :func:`pixel_sets_to_rgb`.

    >>> def plus(r, c, radius):
    ...     return [r - radius, r, r + radius, r], [c, c + radius, c, c - radius]
    >>> rgb = rings_picture(plus, plus, radii=(3,))
    >>> rgb.shape, float(rgb[29, 32, 0])
    ((64, 64, 3), 1.0)
    """
    return pixel_sets_to_rgb((64, 64), concatenated_pixels([draw_reference(32, 32, r)
                                                            for r in radii]),
                             concatenated_pixels([draw_oracle(32, 32, r) for r in radii]))


def fan_picture(draw_reference, draw_oracle, ends=FAN_ENDS) -> np.ndarray:
    """Segments from the centre of a 64 x 64 grid to ``(32 + dr, 32 + dc)`` for each of
    ``ends``, drawn by both sides: ``draw_reference(segments (N, 4)) -> (rr, cc)`` at once,
    ``draw_oracle(r0, c0, r1, c1) -> (rr, cc)`` one segment at a time.

    >>> def dots(r0, c0, r1, c1):
    ...     return np.array([r0, r1]), np.array([c0, c1])
    >>> def batch(segments):
    ...     return concatenated_pixels([dots(*s) for s in segments.tolist()])
    >>> float(fan_picture(batch, dots, ends=((3, 1),))[35, 33, 1])
    1.0
    """
    segments = np.array([(32, 32, 32 + dr, 32 + dc) for dr, dc in ends])
    rr, cc = draw_reference(segments)
    ora = [draw_oracle(*s) for s in segments.tolist()]
    return pixel_sets_to_rgb((64, 64), (rr, cc), (np.concatenate([a for a, _ in ora]),
                                                  np.concatenate([b for _, b in ora])))


def centres_picture(inside_reference, inside_oracle, vertices, size: int = 64) -> np.ndarray:
    """The pixel centres (x = col, y = row) of a ``size x size`` grid that each side's point test
    (``inside(points, vertices) -> bool``) puts in the polygon, moved so that its lowest vertex
    lies one pixel in from the grid's corner, as :func:`pixel_sets_to_rgb`.

    >>> def box(points, vertices):
    ...     return (points[:, 0] <= 3) & (points[:, 1] <= 3)
    >>> int(centres_picture(box, box, np.array([[0.0, 0.0]]), size=8)[..., 0].sum())
    16
    """
    shift = np.floor(vertices.min(axis=0)) - 1
    local = vertices - shift
    rr, cc = np.mgrid[:size, :size]
    centres = np.column_stack([cc.ravel(), rr.ravel()]).astype(float)
    ref = np.asarray(inside_reference(centres, local), bool)
    ora = np.asarray(inside_oracle(centres, local), bool)
    return pixel_sets_to_rgb((size, size), (rr.ravel()[ref], cc.ravel()[ref]),
                             (rr.ravel()[ora], cc.ravel()[ora]))
