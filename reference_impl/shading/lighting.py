"""LIGHT-01..08: light sources and the course's illumination model, per surface point.

The course's complete model ("modèle complet : on ajoute tout, on pondère avec un coefficient
d'atténuation Fd"), coloured (one intensity per colour channel) and summed over the lights::

    I(P) = E + pa Ia C + sum over lights of  Fd S [ pa Ial C + pd Il C cos(theta1)
                                                    + ps Il cos(theta2)^n ]

- ``E`` the material's emission (LIGHT-02: "les objets ... possèdent ce niveau minimum
  d'éclairement", they light nothing else);
- ``pa Ia C`` the ambient light (LIGHT-03) of the scene's ambient lights, and ``pa Ial C`` a
  light's own ambient colour, which belongs to that light and so fades with its Fd and spot factor
  (OpenGL's per-light ``GL_AMBIENT``; the course's formula has only the global ``pa Ia``);
- ``pd Il C cos(theta1)`` Lambert's diffuse reflection (LIGHT-04), theta1 between the normal and
  the light;
- ``ps Il cos(theta2)^n`` the specular reflection: theta2 between the reflected light ray and the
  view direction (Phong 1973, LIGHT-05), or between the normal and the half vector
  ``H = (L + V) / |L + V|`` (Blinn-Phong 1977, LIGHT-06: "version simplifiée/accélérée", no
  reflected ray to evaluate);
- ``Fd = 1 / (k0 + k1 d + k2 d^2)`` the attenuation with the distance d to a point or spot light
  (LIGHT-07), 1 for a directional light. The course names Fd without giving its form nor a clamp
  to 1; this is OpenGL's form, unclamped (so k0 < 1 brightens a light near the surface);
- ``S`` a spot's concentration ``cos(alpha)^exponent`` inside its cone, 0 outside (LIGHT-01).

A light behind the surface (cos(theta1) <= 0) gives neither diffuse nor specular. Colours are
linear RGB; the sum is clipped to [0, 1] at the end. Transparency (LIGHT-08) combines the
colours of surfaces, see :mod:`reference_impl.shading.transparency`.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array
from reference_impl.scene.model import Light, Material


def ambient_light(lights: list[Light]) -> np.ndarray:
    """Ia: the ambient lights' colours times intensities, summed (LIGHT-03).

    >>> ambient_light([Light("ambient", (1.0, 0.5, 0.0), 0.5), Light("ambient", intensity=0.25)])
    array([0.75, 0.5 , 0.25])
    """
    return sum((np.asarray(light.color, float) * light.intensity for light in lights
                if light.type == "ambient"), np.zeros(3))


def check_light(light: Light) -> None:
    """Refuse, in one line, a light the model cannot use: a position or direction that is not
    three finite numbers, a zero direction, attenuation terms negative or all zero.

    >>> check_light(Light("directional", direction=(0, 0, 0)))
    Traceback (most recent call last):
    ...
    reference_impl.errors.InvalidInputError: light.direction: a zero vector points nowhere
    """
    if light.type in ("directional", "spot"):
        direction = finite_array(light.direction, "light.direction", shape=(3,))
        if not np.any(direction):
            raise InvalidInputError("light.direction: a zero vector points nowhere")
    if light.type in ("point", "spot"):
        finite_array(light.position, "light.position", shape=(3,))
        k0, k1, k2 = finite_array(light.attenuation, "light.attenuation", shape=(3,))
        if min(k0, k1, k2) < 0 or k0 + k1 + k2 <= 0:
            raise InvalidInputError(f"light.attenuation: expected k0, k1, k2 >= 0 not all zero, "
                                    f"got {tuple(light.attenuation)}")


def light_vectors(light: Light, points: np.ndarray, check_input: bool = True):
    """Unit vectors from the points towards the light, and the light's strength there.

    Directional light: parallel rays. Point: from its position, isotropic. Spot: a point light
    whose strength is ``cos(alpha)^exponent`` inside the cone of half-angle ``cutoff_deg`` around
    its direction and 0 outside (LIGHT-01). The strength leaves out the attenuation Fd.

    >>> spot = Light("spot", position=(0, 0, 1), direction=(0, 0, -1), cutoff_deg=60, exponent=2)
    >>> to_light, strength = light_vectors(spot, np.array([[0, 0, 0], [1, 0, 0], [3, 0, 0.]]))
    >>> np.round(strength, 6).tolist()          # cos(45 deg)^2 = 0.5; 71.6 deg is outside
    [1.0, 0.5, 0.0]
    """
    if check_input:
        points = finite_array(points, "points", shape=(None, 3))
        check_light(light)
    if light.type in ("directional", "spot"):
        direction = np.asarray(light.direction, np.float64)
        # Scaled by its largest component first: a direction of length 1e-170 would underflow
        # to a zero length when squared, and its light would silently vanish.
        direction = direction / np.max(np.abs(direction))
        direction = direction / np.linalg.norm(direction)
    if light.type == "directional":
        # One direction for every point: normalised once, as each row would be (the same
        # reduction over its three components), and shared.
        to_light = -direction[None]
        length = np.linalg.norm(to_light, axis=-1, keepdims=True)
        to_light = to_light / length if length[0, 0] > 0 else np.zeros_like(to_light)
        return (np.broadcast_to(to_light, points.shape),
                np.full(len(points), float(length[0, 0] > 0)))
    to_light = np.asarray(light.position, np.float64) - points
    length = np.linalg.norm(to_light, axis=-1, keepdims=True)
    # A point at the light's own position receives no defined direction: it gets no light.
    to_light = np.divide(to_light, length, out=np.zeros_like(to_light), where=length > 0)
    strength = (length[:, 0] > 0).astype(np.float64)
    if light.type == "spot":
        cos_alpha = -to_light @ direction
        inside = cos_alpha >= np.cos(np.radians(light.cutoff_deg))
        strength *= np.where(inside, np.clip(cos_alpha, 0, 1) ** light.exponent, 0.0)
    return to_light, strength


def attenuation(light: Light, points: np.ndarray, check_input: bool = True) -> np.ndarray:
    """LIGHT-07: ``Fd = 1 / (k0 + k1 d + k2 d^2)``, d the distance from each point to the light.

    A directional light is at infinity and keeps its strength (Fd = 1).

    >>> lamp = Light("point", position=(0, 0, 0), attenuation=(1.0, 0.5, 0.25))
    >>> attenuation(lamp, np.array([[0, 0, 0], [2, 0, 0.]])).tolist()   # 1/1, 1/(1 + 1 + 1)
    [1.0, 0.3333333333333333]
    """
    if check_input:
        points = finite_array(points, "points", shape=(None, 3))
        check_light(light)
    if light.type not in ("point", "spot"):
        return np.ones(len(points))
    k0, k1, k2 = (float(k) for k in light.attenuation)
    distance = np.linalg.norm(np.asarray(light.position, float) - points, axis=1)
    denominator = k0 + k1 * distance + k2 * distance ** 2
    # Only k0 = 0 at the light's own position divides by zero; light_vectors gives 0 light there.
    return np.divide(1.0, denominator, out=np.zeros_like(distance), where=denominator > 0)


def specular_cosine(model: str, normals, to_light, to_viewer) -> np.ndarray:
    """cos(theta2), clipped at 0: Phong's ``R . V`` (LIGHT-05) or Blinn-Phong's ``N . H``
    (LIGHT-06).

    ``R = 2 (N . L) N - L`` is the light ray reflected about the normal; ``H = (L + V) / |L + V|``
    the half vector between the light and the view directions ("vecteur séparateur point de
    vue - rayon de lumière"). With V = L, both give N . L; a V opposite to L has no half vector
    and gets no highlight.

    >>> n, l, v = np.array([[0, 0, 1.]]), np.array([[0.6, 0, 0.8]]), np.array([[0, 0, 1.]])
    >>> specular_cosine("phong", n, l, v).round(6).tolist()        # R = (-0.6, 0, 0.8)
    [0.8]
    >>> specular_cosine("blinn-phong", n, l, v).round(6).tolist()  # H ~ (0.6, 0, 1.8)
    [0.948683]
    """
    if model == "phong":
        cos_theta = np.einsum("ij,ij->i", normals, to_light)
        reflected = 2 * cos_theta[:, None] * normals - to_light
        return np.clip(np.einsum("ij,ij->i", reflected, to_viewer), 0, None)
    if model == "blinn-phong":
        half = to_light + to_viewer
        length = np.linalg.norm(half, axis=1, keepdims=True)
        half = np.divide(half, length, out=np.zeros_like(half), where=length > 1e-12)
        return np.clip(np.einsum("ij,ij->i", normals, half), 0, None)
    raise InvalidInputError(f"specular_model: expected 'phong' or 'blinn-phong', got {model!r}")


def illumination_terms(points, normals, to_viewer, material: Material, lights: list[Light],
                       check_input: bool = True):
    """The model's two parts at points (N, 3), unclipped: (reflected, added), each (N, 3).

    ``reflected`` is what the surface's colour C multiplies (ambient and diffuse, so a texture
    modulates it, SHADE-04); ``added`` is the emission and the specular highlight, which keep the
    light's colour. :func:`illuminate` is their sum, clipped.

    >>> m = Material(color=(1.0, 0.5, 0.0), ambient=0.5, diffuse=0.5, specular=0.25,
    ...              emission=(0.1, 0.0, 0.0))
    >>> lights = [Light("ambient", intensity=0.2), Light("directional", direction=(0, 0, -1))]
    >>> up = np.array([[0, 0, 1.]])
    >>> reflected, added = illumination_terms(np.zeros((1, 3)), up, up, m, lights)
    >>> reflected.round(6).tolist(), added.round(6).tolist()   # 0.5*0.2*C + 0.5*C; E + 0.25
    ([[0.6, 0.3, 0.0]], [[0.35, 0.25, 0.25]])

    ``to_viewer`` (N, 3) may be None for a material without a specular term, which does not
    use it. ``check_input=False`` skips the checks of the arrays (finite, matching shapes, no zero
    normal) and of the lights (:func:`check_light`), for a caller that has made them: the
    pipeline checks the scene's lights once and derives the arrays from checked geometry.
    """
    if check_input:
        points = finite_array(points, "points", shape=(None, 3))
        normals = finite_array(normals, "normals", shape=(len(points), 3))
        if to_viewer is not None or material.specular > 0:
            to_viewer = finite_array(to_viewer, "to_viewer", shape=(len(points), 3))
        if np.any(np.all(normals == 0, axis=1)):
            raise InvalidInputError("normals: a zero normal has no direction to light")
        for light in lights:
            check_light(light)
    colour = np.asarray(material.color, float)
    reflected = np.broadcast_to(material.ambient * ambient_light(lights) * colour,
                                points.shape).copy()
    added = np.broadcast_to(np.asarray(material.emission, float), points.shape).copy()
    for light in lights:
        if light.type == "ambient":
            continue
        to_light, strength = light_vectors(light, points, check_input=False)
        weight = strength * attenuation(light, points, check_input=False)  # S Fd
        radiance = np.asarray(light.color, float) * light.intensity      # Il
        reflected += (material.ambient * weight)[:, None] * (np.asarray(light.ambient, float)
                                                             * light.intensity * colour)
        cos_theta = np.einsum("ij,ij->i", normals, to_light)
        lit = (cos_theta > 0) * weight
        reflected += (material.diffuse * np.clip(cos_theta, 0, None) * lit)[:, None] * radiance * colour  # noqa: E501 (a mutant's text)
        if material.specular > 0:
            cos_spec = specular_cosine(material.specular_model, normals, to_light, to_viewer)
            added += (material.specular * cos_spec ** material.shininess * lit)[:, None] * radiance
    return reflected, added


def illuminate(points, normals, to_viewer, material: Material, lights: list[Light]) -> np.ndarray:
    """Linear RGB at points (N, 3) with unit normals and unit vectors towards the viewer.

    Faces are lit from their front side only: a light behind the surface (cos(theta) < 0)
    contributes nothing, neither diffuse nor specular.

    >>> m = Material(color=(1.0, 1.0, 1.0), ambient=0.0, diffuse=0.5)
    >>> lamp = Light("point", position=(0, 0, 2), attenuation=(0.0, 0.0, 1.0))
    >>> up = np.array([[0, 0, 1.]])
    >>> illuminate(np.zeros((1, 3)), up, up, m, [lamp]).tolist()      # 0.5 * 1 / 2^2
    [[0.125, 0.125, 0.125]]
    """
    reflected, added = illumination_terms(points, normals, to_viewer, material, lights)
    return np.clip(reflected + added, 0.0, 1.0)
