"""Built-in meshes: cube and icosphere, closed, counter-clockwise seen from outside."""
from collections import Counter

import numpy as np
import pytest

from reference_impl.errors import InvalidInputError
from reference_impl.scene.primitives import cube, icosphere


def outward(vertices, faces):
    """Each face's normal points away from the centre (a convex mesh centred at the origin)."""
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    normals = np.cross(b - a, c - a)
    return np.einsum("ij,ij->i", normals, (a + b + c) / 3) > 0


def closed_and_consistent(faces):
    """Every directed edge appears once and its reverse once: closed, consistently wound."""
    directed = Counter((int(u), int(v)) for f in faces for u, v in zip(f, np.roll(f, -1)))
    return all(n == 1 and directed[(v, u)] == 1 for (u, v), n in directed.items())


def test_cube_literal_corners():
    vertices, faces = cube(2.0)
    assert vertices.shape == (8, 3) and faces.shape == (12, 3) and faces.dtype == np.int64
    assert sorted(map(tuple, vertices.tolist())) == [(x, y, z) for x in (-1, 1) for y in (-1, 1)
                                                     for z in (-1, 1)]


def test_cube_faces_outward_and_closed():
    vertices, faces = cube()
    assert outward(vertices, faces).all()
    assert closed_and_consistent(faces)
    # two triangles per side, each of area 1/2 for the unit cube: total area 6
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    assert np.linalg.norm(np.cross(b - a, c - a), axis=1).sum() / 2 == pytest.approx(6.0)


def test_cube_face_normals_are_the_six_axes():
    vertices, faces = cube()
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    normals = np.cross(b - a, c - a)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    axes = Counter(tuple(np.round(n).astype(int)) for n in normals)
    assert axes == {axis: 2 for axis in [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0),
                                         (0, 0, 1), (0, 0, -1)]}


@pytest.mark.parametrize("subdivisions", [0, 1, 2, 3])
def test_icosphere_counts(subdivisions):
    vertices, faces = icosphere(subdivisions)
    assert len(faces) == 20 * 4 ** subdivisions
    assert len(vertices) == 10 * 4 ** subdivisions + 2
    edges = {tuple(sorted((int(u), int(v)))) for f in faces for u, v in zip(f, np.roll(f, -1))}
    assert len(vertices) - len(edges) + len(faces) == 2          # Euler characteristic


@pytest.mark.parametrize("subdivisions, radius", [(0, 1.0), (2, 0.45), (3, 7.0)])
def test_icosphere_on_the_sphere_outward_and_closed(subdivisions, radius):
    vertices, faces = icosphere(subdivisions, radius)
    np.testing.assert_allclose(np.linalg.norm(vertices, axis=1), radius, rtol=1e-14)
    assert outward(vertices, faces).all()
    assert closed_and_consistent(faces)
    assert faces.min() == 0 and faces.max() == len(vertices) - 1


def test_icosphere_area_approaches_the_sphere():
    vertices, faces = icosphere(4)
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    area = np.linalg.norm(np.cross(b - a, c - a), axis=1).sum() / 2
    assert area == pytest.approx(4 * np.pi, rel=5e-3)


@pytest.mark.parametrize("subdivisions", [-1, 9, 1.5, np.nan, "two"])
def test_icosphere_bad_subdivisions(subdivisions):
    with pytest.raises(InvalidInputError, match="^subdivisions"):
        icosphere(subdivisions)


@pytest.mark.parametrize("radius", [np.nan, np.inf, [1, 2]])
def test_icosphere_bad_radius(radius):
    with pytest.raises(InvalidInputError, match="^radius"):
        icosphere(1, radius)


@pytest.mark.parametrize("radius", [0.0, -1.0])
def test_icosphere_non_positive_radius(radius):
    with pytest.raises(InvalidInputError, match="^radius"):
        icosphere(1, radius)


@pytest.mark.parametrize("size", [np.nan, np.inf, 0.0, -1.0, "big"])
def test_cube_bad_size(size):
    with pytest.raises(InvalidInputError, match="^size"):
        cube(size)
