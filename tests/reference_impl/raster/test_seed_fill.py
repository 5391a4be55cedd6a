"""FILL-06: seed fill, recursive-equivalent (explicit stack) and scan-line with a stack."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.errors import InvalidInputError
from reference_impl.raster.seed_fill import flood_fill, seed_fill_scanline, seed_fill_stack
from tests.properties import examples
from tests.reference_impl.raster.pixels import pixel_mask, same_pixels

FILLS = (seed_fill_stack, seed_fill_scanline)

# Walls 1; a ring around two rooms joined by a diagonal gap at (2, 3)-(3, 4).
ROOMS = np.array([[1, 1, 1, 1, 1, 1, 1, 1],
                  [1, 0, 0, 0, 1, 0, 0, 1],
                  [1, 0, 0, 0, 1, 0, 0, 1],
                  [1, 0, 0, 0, 0, 1, 1, 1],
                  [1, 1, 1, 1, 1, 0, 0, 1],
                  [1, 1, 1, 1, 1, 1, 1, 1]])


@pytest.mark.parametrize("fill", FILLS)
def test_seed_fill_rooms_4_connected(fill):
    expected = np.zeros_like(ROOMS)
    expected[1:4, 1:4] = 1
    expected[3, 4] = 1
    np.testing.assert_array_equal(pixel_mask(*fill(ROOMS, (1, 1)), ROOMS.shape), expected)


@pytest.mark.parametrize("fill", FILLS)
def test_seed_fill_rooms_8_connected_leaks_through_corner(fill):
    expected = (ROOMS == 0).astype(int)
    np.testing.assert_array_equal(pixel_mask(*fill(ROOMS, (1, 1), 8), ROOMS.shape), expected)


@pytest.mark.parametrize("fill", FILLS)
def test_seed_fill_boundary_mode(fill):
    # The course's region defined by a boundary colour: everything not 1 is fillable, whatever
    # its own value (2 and 3 inside the room).
    image = ROOMS.copy()
    image[2, 2], image[1, 3] = 2, 3
    region = pixel_mask(*fill(image, (1, 1), boundary_value=1), image.shape)
    assert region[2, 2] == 1 and region[1, 3] == 1 and region.sum() == 10
    # Seed-value mode stops at the other colours.
    assert pixel_mask(*fill(image, (1, 1)), image.shape).sum() == 8


@pytest.mark.parametrize("fill", FILLS)
def test_seed_fill_seed_on_boundary_is_empty(fill):
    rr, cc = fill(ROOMS, (0, 0), boundary_value=1)
    assert rr.size == 0 and cc.size == 0 and rr.dtype == np.intp


@pytest.mark.parametrize("fill", FILLS)
def test_seed_fill_on_the_wall_fills_the_walls(fill):
    assert fill(ROOMS, (0, 0))[0].size == int(np.sum(ROOMS == 1))


@pytest.mark.parametrize("fill", FILLS)
def test_seed_fill_single_pixel_and_uniform(fill):
    assert same_pixels(fill(np.zeros((1, 1)), (0, 0)), (np.array([0]), np.array([0])))
    rr, cc = fill(np.full((3, 4), 7.5), (2, 3))
    assert rr.size == 12


@pytest.mark.parametrize("fill", FILLS)
def test_seed_fill_bool_image(fill):
    image = np.eye(4, dtype=bool)
    assert fill(image, (0, 0))[0].size == 1
    assert fill(image, (0, 0), 8)[0].size == 4
    assert fill(image, (0, 1))[0].size == 6


def test_seed_fill_scanline_pushes_leftmost_of_each_run():
    # Below the seed's run, row 2 holds two runs: both are reached (a comb).
    comb = np.array([[1, 1, 1, 1, 1, 1, 1],
                     [1, 0, 0, 0, 0, 0, 1],
                     [1, 0, 1, 0, 1, 0, 1],
                     [1, 0, 1, 0, 1, 0, 1],
                     [1, 1, 1, 1, 1, 1, 1]])
    np.testing.assert_array_equal(pixel_mask(*seed_fill_scanline(comb, (1, 3)), comb.shape),
                                  (comb == 0).astype(int))


def test_flood_fill_paints_a_copy():
    image = ROOMS.copy()
    result = flood_fill(image, (1, 1), 5)
    assert np.array_equal(image, ROOMS)                       # input untouched
    assert result.dtype == image.dtype and np.sum(result == 5) == 10
    assert np.sum(flood_fill(image, (1, 1), 5, connectivity=8) == 5) == 16
    assert np.sum(flood_fill(image, (1, 1), 5, boundary_value=1) == 5) == 10


# ---------------------------------------------------------------------------------------------
# Large regions: no recursion limit
# ---------------------------------------------------------------------------------------------
def serpentine(height, width):
    """Walls every other row, each with a gap at alternate ends: one corridor of ~h*w/2."""
    image = np.zeros((height, width), np.uint8)
    image[1::2, :] = 1
    image[1::4, -1] = 0
    image[3::4, 0] = 0
    return image


@pytest.mark.timeout(60)
@pytest.mark.parametrize("fill", FILLS)
def test_seed_fill_2000_by_2000_region(fill):
    image = np.zeros((2000, 2000), np.uint8)
    image[1000, 3:1997] = 1                                   # a wall to walk around
    rr, cc = fill(image, (0, 0))
    assert rr.size == 2000 * 2000 - 1994


@pytest.mark.timeout(60)
@pytest.mark.parametrize("fill", FILLS)
def test_seed_fill_deep_serpentine(fill):
    # A corridor 250,000 pixels long: a recursive fill would need that many nested calls.
    image = serpentine(999, 500)
    rr, cc = fill(image, (0, 0))
    assert rr.size == int(np.sum(image == 0))


@pytest.mark.timeout(60)
def test_seed_fill_scanline_2000_by_2000_serpentine_8_connected():
    image = serpentine(2000, 2000)
    assert seed_fill_scanline(image, (0, 0), 8)[0].size == int(np.sum(image == 0))


# ---------------------------------------------------------------------------------------------
# Properties
# ---------------------------------------------------------------------------------------------
@settings(max_examples=examples(60), deadline=None)
@given(st.integers(1, 30), st.integers(1, 30), st.floats(0.2, 0.8), st.integers(0, 2 ** 31),
       st.sampled_from([4, 8]))
def test_seed_fill_stack_equals_scanline(height, width, density, seed, connectivity):
    rng = np.random.default_rng(seed)
    image = (rng.random((height, width)) < density).astype(np.int8)
    start = (int(rng.integers(height)), int(rng.integers(width)))
    a = seed_fill_stack(image, start, connectivity)
    assert same_pixels(a, seed_fill_scanline(image, start, connectivity))
    assert same_pixels(a, seed_fill_scanline(image, start, connectivity,
                                      boundary_value=1 - int(image[start])))


@settings(max_examples=examples(40), deadline=None)
@given(st.integers(2, 25), st.integers(2, 25), st.integers(0, 2 ** 31))
def test_seed_fill_region_is_closed_and_connected(height, width, seed):
    rng = np.random.default_rng(seed)
    image = rng.integers(0, 3, (height, width))
    start = (int(rng.integers(height)), int(rng.integers(width)))
    region = pixel_mask(*seed_fill_scanline(image, start), image.shape).astype(bool)
    assert region[start] and np.all(image[region] == image[start])
    # Closed: no 4-neighbour of the region has the seed's value without being in it.
    padded = np.pad(region, 1)
    neighbours = (padded[:-2, 1:-1] | padded[2:, 1:-1] | padded[1:-1, :-2] | padded[1:-1, 2:])
    assert not np.any(neighbours & ~region & (image == image[start]))


@settings(max_examples=examples(30), deadline=None)
@given(st.integers(2, 25), st.integers(2, 25), st.integers(0, 2 ** 31), st.sampled_from([4, 8]))
def test_seed_fill_matches_skimage_flood(height, width, seed, connectivity):
    segmentation = pytest.importorskip("skimage.segmentation")
    rng = np.random.default_rng(seed)
    image = rng.integers(0, 2, (height, width))
    start = (int(rng.integers(height)), int(rng.integers(width)))
    expected = segmentation.flood(image, start, connectivity={4: 1, 8: 2}[connectivity])
    got = pixel_mask(*seed_fill_scanline(image, start, connectivity), image.shape).astype(bool)
    np.testing.assert_array_equal(got, expected)


# ---------------------------------------------------------------------------------------------
# Bad input
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("fill", FILLS + (lambda im, s, c=4, boundary_value=None:
                                          flood_fill(im, s, 9, c, boundary_value),))
def test_seed_fill_bad_input(fill):
    with pytest.raises(InvalidInputError, match="outside the image"):
        fill(ROOMS, (6, 0))
    with pytest.raises(InvalidInputError, match="outside the image"):
        fill(ROOMS, (0, -1))
    with pytest.raises(InvalidInputError, match="seed"):
        fill(ROOMS, (1.5, 1))
    with pytest.raises(InvalidInputError, match="seed"):
        fill(ROOMS, (1, 1, 1))
    with pytest.raises(InvalidInputError, match="seed"):
        fill(ROOMS, (np.nan, 1))
    with pytest.raises(InvalidInputError, match="connectivity"):
        fill(ROOMS, (1, 1), 6)
    with pytest.raises(InvalidInputError, match="image"):
        fill(np.zeros((3, 3, 3)), (1, 1))
    with pytest.raises(InvalidInputError, match="image"):
        fill(np.zeros((0, 3)), (0, 0))
    with pytest.raises(InvalidInputError, match="image"):
        fill(np.array([["a", "b"]]), (0, 0))
    with pytest.raises(InvalidInputError, match="NaN"):
        fill(np.array([[0.0, np.nan]]), (0, 0))
    with pytest.raises(InvalidInputError, match="boundary_value"):
        fill(ROOMS, (1, 1), 4, [1, 2])
    with pytest.raises(InvalidInputError, match="boundary_value"):
        fill(ROOMS.astype(float), (1, 1), 4, float("nan"))


# ------------------------------------------------- review fixes: values that are not numbers
@pytest.mark.parametrize("fill", [seed_fill_stack, seed_fill_scanline])
def test_seed_fill_boundary_value_must_be_a_number(fill):
    # a string, an object or a float32 NaN compared unequal to every pixel: the whole image
    for value in ("a", object(), np.float32(np.nan), [[1], [1, 2]]):
        with pytest.raises(InvalidInputError, match="boundary_value"):
            fill(np.zeros((3, 3)), (0, 0), 4, value)


def test_seed_fill_ragged_image_error():
    with pytest.raises(InvalidInputError, match="image"):
        seed_fill_stack([[0, 1], [1]], (0, 0))


def test_flood_fill_new_value_must_fit():
    for value in ("a", None, 1000, 2.5):
        with pytest.raises(InvalidInputError, match="new_value"):
            flood_fill(np.zeros((3, 3), np.int8), (0, 0), value)
    assert flood_fill(np.zeros((2, 2), bool), (0, 0), 1).all()
    assert flood_fill(np.zeros((1, 2)), (0, 0), 0.1).tolist() == [[0.1, 0.1]]
