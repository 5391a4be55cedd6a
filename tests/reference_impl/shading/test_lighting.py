"""LIGHT-01..05 (and the parts of 02, 08 the model has): light sources, ambient, Lambert
diffuse, Phong specular, spot cones, several lights, emission."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.errors import InvalidInputError
from reference_impl.scene.model import Light, Material
from reference_impl.shading.lighting import illuminate, light_vectors
from tests.properties import examples

ORIGIN = np.zeros((1, 3))
UP = np.array([[0.0, 0.0, 1.0]])
WHITE = (1.0, 1.0, 1.0)


def matte(color=WHITE, ambient=0.0, diffuse=1.0, specular=0.0, shininess=1.0,
          emission=(0.0, 0.0, 0.0)):
    return Material("test", color, ambient, diffuse, specular, shininess, emission)


def direction_at(degrees):
    """Unit vector in the x-z plane at ``degrees`` from the normal +z, towards +x."""
    theta = np.radians(degrees)
    return np.array([np.sin(theta), 0.0, np.cos(theta)])


def from_light_at(degrees):
    """A directional light arriving at ``degrees`` from the normal (direction = where it goes)."""
    return Light("directional", direction=tuple(-direction_at(degrees)))


def shade(material, lights, points=ORIGIN, normals=UP, to_viewer=UP):
    return illuminate(points, normals, to_viewer, material, lights)


# -------------------------------------------------------------------------------- LIGHT-03
def test_illuminate_ambient_only_is_pa_ia_c():
    # Ip = pa Ia, per channel times the material colour
    material = matte(color=(1.0, 0.5, 0.25), ambient=0.2, diffuse=0.9)
    ambient = Light("ambient", color=(1.0, 1.0, 0.5), intensity=0.5)
    np.testing.assert_allclose(shade(material, [ambient]), [[0.1, 0.05, 0.0125]], rtol=1e-15)


def test_illuminate_no_light_is_black():
    assert shade(matte(ambient=0.5), []).tolist() == [[0, 0, 0]]


def test_illuminate_ambient_lights_add_up():
    material = matte(ambient=0.5)
    lights = [Light("ambient", intensity=0.2), Light("ambient", intensity=0.4)]
    np.testing.assert_allclose(shade(material, lights), [[0.3, 0.3, 0.3]])


def test_illuminate_emission_is_a_floor():
    # LIGHT-02: the object's own light, seen even without any light source
    material = matte(emission=(0.1, 0.2, 0.3))
    np.testing.assert_allclose(shade(material, []), [[0.1, 0.2, 0.3]])
    np.testing.assert_allclose(shade(material, [from_light_at(180)]), [[0.1, 0.2, 0.3]])


# -------------------------------------------------------------------------------- LIGHT-04
@pytest.mark.parametrize("degrees, cosine", [(0, 1.0), (60, 0.5), (90, 0.0),
                                             (45, 0.5 ** 0.5), (120, 0.0), (180, 0.0)])
def test_illuminate_lambert_cosine(degrees, cosine):
    # Ip = pd Il cos(theta); a light behind the surface (theta > 90) contributes 0
    material = matte(color=(1.0, 0.5, 0.2), diffuse=0.8)
    np.testing.assert_allclose(shade(material, [from_light_at(degrees)]),
                               [np.multiply(0.8 * cosine, (1.0, 0.5, 0.2))], atol=1e-15)


def test_illuminate_lambert_does_not_depend_on_the_viewer():
    material = matte(diffuse=0.7)
    light = [from_light_at(60)]
    for viewer in (0, 30, 80):
        np.testing.assert_allclose(shade(material, light, to_viewer=[direction_at(viewer)]),
                                   [[0.35, 0.35, 0.35]])


def test_illuminate_light_colour_and_intensity():
    light = Light("directional", color=(1.0, 0.5, 0.0), intensity=0.5, direction=(0, 0, -1))
    np.testing.assert_allclose(shade(matte(color=(0.5, 1.0, 1.0)), [light]),
                               [[0.25, 0.25, 0.0]])


def test_illuminate_light_behind_gives_no_specular_either():
    material = matte(diffuse=1.0, specular=1.0, shininess=1.0)
    # light under the surface, viewer on its mirror direction below: still nothing
    assert shade(material, [from_light_at(150)], to_viewer=[-direction_at(150)]).tolist() == \
        [[0, 0, 0]]


def test_illuminate_result_is_clipped_to_one():
    lights = [Light("directional", intensity=3.0, direction=(0, 0, -1))]
    assert shade(matte(), lights).tolist() == [[1, 1, 1]]


# -------------------------------------------------------------------------------- LIGHT-05
def test_illuminate_phong_peak_on_the_reflected_ray():
    # light at 30 degrees on one side: the reflected ray leaves at 30 degrees on the other
    material = matte(diffuse=0.0, specular=0.6, shininess=20)
    peak = shade(material, [from_light_at(30)], to_viewer=[direction_at(-30)])
    np.testing.assert_allclose(peak, [[0.6, 0.6, 0.6]], atol=1e-12)
    for off in (-50, -10, 0, 20):
        elsewhere = shade(material, [from_light_at(30)], to_viewer=[direction_at(off)])
        assert elsewhere[0, 0] < peak[0, 0]


@pytest.mark.parametrize("shininess, off_degrees, expected", [(1, 60, 0.5), (2, 60, 0.25),
                                                              (3, 60, 0.125), (10, 0, 1.0),
                                                              (4, 45, 0.25), (2, 90, 0.0)])
def test_illuminate_phong_cos_power_falloff(shininess, off_degrees, expected):
    # Is = ps Il cos(theta')^n, theta' between the reflected ray and the viewer
    material = matte(diffuse=0.0, specular=1.0, shininess=shininess)
    viewer = direction_at(-20 + off_degrees)          # reflected ray at -20 degrees
    result = shade(material, [from_light_at(20)], to_viewer=[viewer])
    np.testing.assert_allclose(result, [[expected] * 3], atol=1e-12)


def test_illuminate_specular_is_the_light_colour_not_the_material():
    material = matte(color=(1.0, 0.0, 0.0), diffuse=0.0, specular=0.5)
    light = Light("directional", color=(0.0, 1.0, 1.0), direction=(0, 0, -1))
    np.testing.assert_allclose(shade(material, [light]), [[0.0, 0.5, 0.5]])


def test_illuminate_diffuse_plus_specular():
    material = matte(color=(0.5, 0.5, 0.5), ambient=0.2, diffuse=0.6, specular=0.3, shininess=2)
    lights = [Light("ambient", intensity=0.5), from_light_at(60)]
    viewer = direction_at(-60 + 45)       # 45 degrees off the reflected ray: cos^2 = 1/2
    expected = 0.2 * 0.5 * 0.5 + 0.6 * 0.5 * 0.5 + 0.3 * 0.5
    np.testing.assert_allclose(shade(material, lights, to_viewer=[viewer]), [[expected] * 3],
                               atol=1e-12)


# -------------------------------------------------------------------------------- LIGHT-01
def test_light_vectors_directional_is_parallel():
    light = Light("directional", direction=(0.0, 0.0, -2.0))
    points = np.array([[0.0, 0, 0], [10, 0, 0], [-3, 5, 1]])
    to_light, strength = light_vectors(light, points)
    np.testing.assert_allclose(to_light, [[0, 0, 1]] * 3)
    np.testing.assert_array_equal(strength, [1, 1, 1])


@settings(max_examples=examples(60), deadline=None)
@given(st.lists(st.floats(-1e3, 1e3, allow_nan=False).filter(lambda v: abs(v) > 1e-200),
                min_size=3, max_size=3))
def test_light_vectors_directional_normalised_once_equals_each_row(direction):
    # The direction is normalised once and shared: the numbers each point's own normalisation
    # of the scaled direction gives, bit for bit.
    light = Light("directional", direction=tuple(direction))
    points = np.random.default_rng(0).normal(size=(7, 3))
    to_light, strength = light_vectors(light, points)
    unit = np.asarray(direction) / np.max(np.abs(direction))
    unit = -np.broadcast_to(unit / np.linalg.norm(unit), points.shape)
    np.testing.assert_array_equal(to_light, unit / np.linalg.norm(unit, axis=-1, keepdims=True))
    np.testing.assert_array_equal(strength, np.ones(7))


def test_light_vectors_point_light_radiates_from_its_position():
    light = Light("point", position=(0.0, 0.0, 1.0))
    to_light, strength = light_vectors(light, np.array([[0.0, 0, 0], [1, 0, 0]]))
    np.testing.assert_allclose(to_light, [[0, 0, 1], [-0.5 ** 0.5, 0, 0.5 ** 0.5]])
    np.testing.assert_array_equal(strength, [1, 1])      # isotropic


def test_illuminate_directional_versus_point():
    points = np.array([[0.0, 0, 0], [10, 0, 0]])
    normals = np.repeat(UP, 2, axis=0)
    directional = illuminate(points, normals, normals, matte(), [from_light_at(0)])
    point = illuminate(points, normals, normals, matte(), [Light("point", position=(0, 0, 1))])
    np.testing.assert_allclose(directional[:, 0], [1, 1])
    np.testing.assert_allclose(point[:, 0], [1, 1 / np.sqrt(101)])


SPOT = Light("spot", position=(0.0, 0.0, 5.0), direction=(0.0, 0.0, -1.0), cutoff_deg=30,
             exponent=2)


@pytest.mark.parametrize("alpha, strength", [(0, 1.0), (20, np.cos(np.radians(20)) ** 2),
                                             (29.9, np.cos(np.radians(29.9)) ** 2),
                                             (30.1, 0.0), (40, 0.0)])
def test_light_vectors_spot_cone(alpha, strength):
    point = np.array([[5 * np.tan(np.radians(alpha)), 0.0, 0.0]])
    _, result = light_vectors(SPOT, point)
    np.testing.assert_allclose(result, [strength], atol=1e-12)


def test_illuminate_spot_inside_and_outside():
    # inside the cone: diffuse cos(theta) times the concentration cos(alpha)^2 (theta = alpha)
    alpha = np.radians(20)
    points = np.array([[5 * np.tan(alpha), 0, 0], [5 * np.tan(np.radians(40)), 0, 0]])
    normals = np.repeat(UP, 2, axis=0)
    result = illuminate(points, normals, normals, matte(), [SPOT])
    np.testing.assert_allclose(result[:, 0], [np.cos(alpha) ** 3, 0.0], atol=1e-12)


def test_light_vectors_spot_behind_is_dark():
    _, result = light_vectors(SPOT, np.array([[0.0, 0.0, 9.0]]))
    assert result.tolist() == [0.0]


def test_illuminate_several_lights_sum():
    material = matte(diffuse=0.5)
    one = shade(material, [from_light_at(60)])
    both = shade(material, [from_light_at(60), from_light_at(-60)])
    np.testing.assert_allclose(both, 2 * one)


@settings(max_examples=examples(50), deadline=None)
@given(st.floats(0, 89), st.floats(0, 1), st.floats(0, 1))
def test_illuminate_lambert_matches_cosine(degrees, diffuse, ambient):
    material = matte(ambient=ambient, diffuse=diffuse)
    result = shade(material, [Light("ambient", intensity=0.3), from_light_at(degrees)])
    expected = min(1.0, 0.3 * ambient + diffuse * np.cos(np.radians(degrees)))
    np.testing.assert_allclose(result, [[expected] * 3], atol=1e-12)


# -------------------------------------------------------------------------------- bad input
BAD_INPUTS = {
    "NaN point": dict(points=np.array([[np.nan, 0, 0]])),
    "inf normal": dict(normals=np.array([[0, 0, np.inf]])),
    "NaN viewer": dict(to_viewer=np.array([[0, np.nan, 1.0]])),
    "points wrong shape": dict(points=np.zeros((1, 2))),
    "normals count": dict(normals=np.zeros((2, 3)) + UP),
    "zero normal": dict(normals=np.zeros((1, 3))),
}


@pytest.mark.parametrize("override", BAD_INPUTS.values(), ids=BAD_INPUTS.keys())
@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_illuminate_bad_input(override):
    args = dict(points=ORIGIN, normals=UP, to_viewer=UP) | override
    with pytest.raises(InvalidInputError, match="^(points|normals|to_viewer)"):
        illuminate(args["points"], args["normals"], args["to_viewer"], matte(specular=0.5),
                   [from_light_at(10)])


def test_light_vectors_light_at_the_point_gives_no_light():
    # The direction to a light at the point itself is undefined: that point gets no light
    # (rather than NaN), while the others are lit as usual.
    points = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    to_light, strength = light_vectors(Light("point", position=(0.0, 0.0, 0.0)), points)
    np.testing.assert_array_equal(to_light, [[0, 0, 0], [0, 0, 1]])
    np.testing.assert_array_equal(strength, [0, 1])


@pytest.mark.parametrize("light, points", [
    (Light("spot", position=(0.0, 0.0, 1.0), direction=(0.0, 0.0, 0.0)), ORIGIN),
    (Light("directional", direction=(0.0, 0.0, 0.0)), ORIGIN),
    (Light("point", position=(0.0, 0.0, 1.0)), np.array([[np.nan, 0.0, 0.0]])),
])
@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_light_vectors_bad_input(light, points):
    with pytest.raises(InvalidInputError):
        light_vectors(light, points)
