"""Reading texture images (SHADE-04): PPM/PGM here, other formats with Pillow when installed.

The one reader of image files, as ``mesh_files`` is of meshes: the rest of ``reference_impl``
imports numpy alone.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError


def read_image(path) -> np.ndarray:
    """An image file as (H, W, 3) values in [0, 1], row 0 at the top; 8-bit values / 255, no gamma.

    Binary and text PPM/PGM (P6, P5, P3, P2) are read here; other formats (PNG...) with Pillow
    when it is installed.
    """
    from pathlib import Path
    path = Path(path)
    return decode_image(path.read_bytes(), str(path))


def decode_image(data: bytes, name: str, max_side: int | None = None) -> np.ndarray:
    """:func:`read_image` of bytes already read; an image wider or taller than ``max_side`` is
    refused from its header, before its pixels are decoded (a small PNG can hold a huge image).

    >>> decode_image(b"P2 2 1 255 0 255", "tiny.pgm")[0, :, 0].tolist()
    [0.0, 1.0]
    """
    if data[:2] in (b"P2", b"P3", b"P5", b"P6"):
        return _read_netpbm(data, name, max_side)
    try:
        from PIL import Image
    except ImportError:
        raise InvalidInputError(f"{name}: only PPM/PGM can be read without Pillow "
                                f"(pip install pillow)") from None
    import io
    try:
        with Image.open(io.BytesIO(data)) as image:
            if max_side is not None and max(image.size) > max_side:
                raise InvalidInputError(f"{name}: an image at most {max_side} pixels a side, "
                                        f"got {image.size[0]} x {image.size[1]}")
            pixels = np.asarray(image.convert("RGB"), dtype=np.float64)
    except InvalidInputError:
        raise
    except Exception as exc:  # Pillow raises many kinds; all mean "not a readable image"
        raise InvalidInputError(f"{name}: not an image Pillow can read ({exc})") from None
    return pixels / 255.0


def _read_netpbm(data: bytes, name: str, max_side: int | None = None) -> np.ndarray:
    """PPM (colour) or PGM (grey), maximum value <= 255."""
    magic = data[:2]
    tokens: list[bytes] = []
    position = 2
    while len(tokens) < 3:          # width, height, maxval, separated by whitespace or comments
        while position < len(data) and data[position:position + 1].isspace():
            position += 1
        if data[position:position + 1] == b"#":
            position = data.find(b"\n", position) + 1 or len(data)
            continue
        end = position
        while end < len(data) and not data[end:end + 1].isspace():
            end += 1
        if end == position:
            raise InvalidInputError(f"{name}: truncated PPM/PGM header")
        tokens.append(data[position:end])
        position = end
    try:
        width, height, maxval = (int(t) for t in tokens)
    except ValueError:
        raise InvalidInputError(f"{name}: PPM/PGM header is not three integers") from None
    if width < 1 or height < 1 or not 0 < maxval <= 255:
        raise InvalidInputError(f"{name}: expected positive sizes and a maximum value <= 255")
    if max_side is not None and max(width, height) > max_side:
        raise InvalidInputError(f"{name}: an image at most {max_side} pixels a side, got "
                                f"{width} x {height}")
    channels = 3 if magic in (b"P3", b"P6") else 1
    count = width * height * channels
    if magic in (b"P5", b"P6"):
        values = np.frombuffer(data[position + 1:position + 1 + count], np.uint8)
    else:
        values = np.array(data[position:].split()[:count], dtype=np.int64)
    if len(values) != count:
        raise InvalidInputError(f"{name}: expected {count} pixel values, found {len(values)}")
    pixels = values.reshape(height, width, channels).astype(np.float64) / maxval
    return np.repeat(pixels, 3, axis=2) if channels == 1 else pixels
