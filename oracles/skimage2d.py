"""Oracle: scikit-image's 2D drawing, measuring and filtering functions.

Conventions (scikit-image's, which the reference's 2D rasterisers share on purpose):
- Coordinates are (row, column) integers; functions return index arrays ``rr, cc`` (and ``val``
  for antialiased ones) in the order scikit-image draws them, which this adapter does not sort.
- ``skimage.draw.polygon`` fills the pixels whose centre (r, c) lies inside the polygon given in
  the same (row, column) coordinates, i.e. pixel centres at integer coordinates, not at +0.5.
- ``flood_fill``'s ``connectivity`` follows ``scipy.ndimage``: 1 is 4-connected, 2 is 8-connected.
Every function returns plain numpy arrays; nothing here converts scikit-image's results.
"""
from __future__ import annotations

import numpy as np


class SkimageOracle:
    name = "skimage"
    capabilities = frozenset({"line", "line_aa", "circle_perimeter", "ellipse_perimeter",
                              "polygon", "points_in_poly", "flood_fill", "downscale_local_mean",
                              "gaussian"})

    def available(self) -> tuple[bool, str]:
        try:
            import skimage
        except ImportError as exc:
            return False, f"scikit-image is not installed ({exc}); pip install '.[2d]'"
        # skimage's __init__.pyi names __version__ in __all__ but does not declare it.
        return True, f"scikit-image {skimage.__version__}"  # type: ignore[attr-defined]

    def line(self, r0: int, c0: int, r1: int, c1: int):
        from skimage.draw import line
        return line(int(r0), int(c0), int(r1), int(c1))

    def line_aa(self, r0: int, c0: int, r1: int, c1: int):
        from skimage.draw import line_aa
        return line_aa(int(r0), int(c0), int(r1), int(c1))

    def circle_perimeter(self, r: int, c: int, radius: int, method: str = "bresenham"):
        """``method`` is ``"bresenham"`` (midpoint) or ``"andres"`` (Andres' arithmetic circle)."""
        from skimage.draw import circle_perimeter
        return circle_perimeter(int(r), int(c), int(radius), method=method)

    def ellipse_perimeter(self, r: int, c: int, r_radius: int, c_radius: int):
        from skimage.draw import ellipse_perimeter
        return ellipse_perimeter(int(r), int(c), int(r_radius), int(c_radius))

    def polygon(self, rows, cols, shape=None):
        from skimage.draw import polygon
        return polygon(np.asarray(rows, float), np.asarray(cols, float), shape=shape)

    def points_in_poly(self, points, vertices) -> np.ndarray:
        from skimage.measure import points_in_poly
        return points_in_poly(np.asarray(points, float), np.asarray(vertices, float))

    def flood_fill(self, image: np.ndarray, seed: tuple[int, int], new_value, connectivity: int):
        """``connectivity`` 4 or 8 (converted to scipy's 1 or 2)."""
        from skimage.segmentation import flood_fill
        return flood_fill(image, tuple(seed), new_value, connectivity={4: 1, 8: 2}[connectivity])

    def downscale_local_mean(self, image: np.ndarray, factor: int) -> np.ndarray:
        """Box filter + decimation by ``factor`` along both image axes (channels kept)."""
        from skimage.transform import downscale_local_mean
        factors = (factor, factor) + (1,) * (image.ndim - 2)
        return downscale_local_mean(image, factors)

    def gaussian(self, image: np.ndarray, sigma: float, truncate: float = 4.0,
                 mode: str = "nearest") -> np.ndarray:
        """Gaussian blur of a float image, channels kept apart, no rescaling of values."""
        from skimage.filters import gaussian
        return gaussian(image, sigma=sigma, truncate=truncate, mode=mode,
                        preserve_range=True, channel_axis=-1 if image.ndim == 3 else None)
