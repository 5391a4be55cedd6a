"""LIGHT-02, -03 (per light), -06, -07, -01 (with attenuation): the rest of the course's model."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_impl.errors import InvalidInputError
from reference_impl.scene.model import Light, Material
from reference_impl.shading.lighting import (
    attenuation,
    illuminate,
    illumination_terms,
    specular_cosine,
)
from tests.properties import examples

ORIGIN = np.zeros((1, 3))
UP = np.array([[0.0, 0.0, 1.0]])


def glossy(model="blinn-phong", shininess=1.0, **kw):
    return Material("g", (1.0, 1.0, 1.0), kw.pop("ambient", 0.0), kw.pop("diffuse", 0.0),
                    kw.pop("specular", 1.0), shininess, specular_model=model, **kw)


def at(degrees):
    theta = np.radians(degrees)
    return np.array([[np.sin(theta), 0.0, np.cos(theta)]])


# -------------------------------------------------------------------------------- LIGHT-06
def test_specular_cosine_blinn_is_cos_of_half_the_angle():
    # L at 60 degrees, V along N: H at 30 degrees, N.H = cos(30); Phong's R.V = cos(60)
    np.testing.assert_allclose(specular_cosine("blinn-phong", UP, at(60), UP), [np.sqrt(3) / 2])
    np.testing.assert_allclose(specular_cosine("phong", UP, at(60), UP), [0.5])


def test_specular_cosine_blinn_peak_where_h_is_n():
    # V mirrors L about N: H = N, cos = 1 for both models
    for model in ("phong", "blinn-phong"):
        np.testing.assert_allclose(specular_cosine(model, UP, at(40), at(-40)), [1.0])


def test_specular_cosine_opposite_view_has_no_half_vector():
    light, view = np.array([[0.6, 0.0, 0.8]]), np.array([[-0.6, 0.0, -0.8]])
    assert specular_cosine("blinn-phong", UP, light, view).tolist() == [0.0]


def test_specular_cosine_unknown_model():
    with pytest.raises(InvalidInputError, match="specular_model"):
        specular_cosine("cook-torrance", UP, UP, UP)


def test_illuminate_blinn_phong_power():
    # ps Il (N.H)^n: light at 60, V = N, n = 4: cos(30)^4 = 0.5625
    light = Light("directional", direction=tuple(-at(60)[0]))
    np.testing.assert_allclose(illuminate(ORIGIN, UP, UP, glossy(shininess=4.0), [light]),
                               [[0.5625] * 3])


@settings(max_examples=examples(50))
@given(st.floats(0, 80), st.floats(0, 80), st.floats(1, 64))
def test_specular_cosine_blinn_never_below_phong(light_deg, view_deg, shininess):
    # N.H >= R.V when both lie in the plane of incidence on opposite sides: (N.H)^n >= (R.V)^n
    blinn = specular_cosine("blinn-phong", UP, at(light_deg), at(-view_deg))
    phong = specular_cosine("phong", UP, at(light_deg), at(-view_deg))
    assert blinn[0] ** shininess >= phong[0] ** shininess - 1e-12


# -------------------------------------------------------------------------------- LIGHT-07
def test_attenuation_literal_terms():
    lamp = Light("point", position=(0.0, 0.0, 3.0), attenuation=(1.0, 0.5, 0.25))
    # d = 3: 1 / (1 + 1.5 + 2.25) = 1 / 4.75
    np.testing.assert_allclose(attenuation(lamp, ORIGIN), [1 / 4.75])


def test_attenuation_directional_is_one():
    sun = Light("directional", direction=(0, 0, -1), attenuation=(0.0, 0.0, 5.0))
    assert attenuation(sun, ORIGIN).tolist() == [1.0]


def test_attenuation_is_not_clamped_to_one():
    lamp = Light("point", position=(0.0, 0.0, 1.0), attenuation=(0.25, 0.0, 0.0))
    assert attenuation(lamp, ORIGIN).tolist() == [4.0]


def test_attenuation_rejects_negative_or_zero_terms():
    for terms in ((0.0, 0.0, 0.0), (1.0, -0.5, 0.0)):
        with pytest.raises(InvalidInputError, match="attenuation"):
            attenuation(Light("point", position=(0, 0, 1), attenuation=terms), ORIGIN)


def test_illuminate_attenuation_weights_diffuse_and_specular_not_ambient():
    # I = pa Ia + Fd (pd Il cos + ps Il cos^n) with d = 2, Fd = 1 / (0 + 0 + 4)
    material = Material("m", (1, 1, 1), 0.5, 0.6, 0.2, 1.0, specular_model="blinn-phong")
    lights = [Light("ambient", intensity=0.2),
              Light("point", position=(0.0, 0.0, 2.0), attenuation=(0.0, 0.0, 1.0))]
    np.testing.assert_allclose(illuminate(ORIGIN, UP, UP, material, lights),
                               [[0.1 + (0.6 + 0.2) / 4] * 3])


@settings(max_examples=examples(50))
@given(st.floats(0.1, 10), st.floats(0.1, 10), st.floats(0, 2), st.floats(0, 2))
def test_attenuation_decreases_with_distance(near, farther, k1, k2):
    lamp = Light("point", position=(0.0, 0.0, 0.0), attenuation=(1.0, k1, k2))
    points = np.array([[near, 0, 0], [near + farther, 0, 0]])
    closer, far = attenuation(lamp, points)
    assert far <= closer


# -------------------------------------------------------------------------------- LIGHT-01
def test_illuminate_spot_attenuated_and_concentrated():
    # spot 2 above, aimed 45 degrees away from the point: cos(45)^2 = 0.5, Fd = 1 / (1 + 2)
    spot = Light("spot", position=(0.0, 0.0, 2.0), direction=(1.0, 0.0, -1.0), cutoff_deg=50,
                 exponent=2.0, attenuation=(1.0, 1.0, 0.0))
    material = Material("m", (1, 1, 1), 0.0, 1.0)
    np.testing.assert_allclose(illuminate(ORIGIN, UP, UP, material, [spot]), [[0.5 / 3] * 3])


# -------------------------------------------------------------------------------- LIGHT-02, 03
def test_illumination_terms_emission_is_added_not_reflected():
    material = Material("m", (0.5, 0.5, 0.5), 1.0, 1.0, emission=(0.2, 0.1, 0.0))
    reflected, added = illumination_terms(ORIGIN, UP, UP, material, [])
    assert reflected.tolist() == [[0, 0, 0]] and added.tolist() == [[0.2, 0.1, 0.0]]


def test_illuminate_light_ambient_is_pa_ial_c_weighted_by_fd_and_spot():
    # a light behind the surface still gives its own ambient: pa Ial C Fd = 0.5 * 0.8 * C / 2
    lamp = Light("point", position=(0.0, 0.0, -1.0), ambient=(0.8, 0.8, 0.8),
                 attenuation=(1.0, 1.0, 0.0))
    material = Material("m", (1.0, 0.5, 0.25), 0.5, 1.0)
    np.testing.assert_allclose(illuminate(ORIGIN, UP, UP, material, [lamp]),
                               [[0.2, 0.1, 0.05]])
    outside = Light("spot", position=(0.0, 0.0, 1.0), direction=(0.0, 0.0, 1.0),
                    ambient=(0.8, 0.8, 0.8))
    assert illuminate(ORIGIN, UP, UP, material, [outside]).tolist() == [[0, 0, 0]]


def test_illuminate_global_and_light_ambient_add_up():
    lights = [Light("ambient", intensity=0.25),
              Light("directional", direction=(0, 0, 1), ambient=(0.5, 0.5, 0.5))]
    np.testing.assert_allclose(illuminate(ORIGIN, UP, UP, Material("m", (1, 1, 1), 1.0, 1.0),
                                          lights), [[0.75] * 3])
