"""HSR-01: backface culling, the course's test (eye - P) . N > 0, for perspective (eye, w = 1)
and parallel projections (direction towards the viewer, w = 0)."""
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from reference_impl.camera.projection import (
    centre_of_projection,
    oblique,
    orthographic,
    perspective,
)
from reference_impl.camera.viewing import look_at
from reference_impl.errors import InvalidInputError
from reference_impl.scene.primitives import cube
from reference_impl.visibility.backface import front_facing, front_facing_mesh
from tests.properties import examples

# counter-clockwise seen from +z: its front normal is +z
FLOOR = np.array([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]])


@pytest.mark.parametrize("eye, expected", [
    ([0, 0, 5, 1], True),                 # perspective eye in front
    ([0, 0, -5, 1], False),               # behind
    ([10, -7, 0.01, 1], True),            # barely in front, far to the side
    ([0.2, 0.2, 0, 1], False),            # in the face's plane: edge-on, culled
    ([5, 5, 0, 1], False),                # in the plane, outside the face: still edge-on
    ([0, 0, 1, 0], True),                 # parallel projection, viewer towards +z
    ([0, 0, -1, 0], False),
    ([1, 1, 0, 0], False),                # projectors parallel to the face: edge-on
    ([3, 0, 0.5, 0], True),               # oblique projectors, from the front side
])
def test_front_facing_literal(eye, expected):
    assert front_facing(FLOOR, eye).tolist() == [expected]


def test_front_facing_uses_the_winding():
    clockwise = FLOOR[:, ::-1]
    assert front_facing(clockwise, [0, 0, 5, 1]).tolist() == [False]
    assert front_facing(clockwise, [0, 0, -5, 1]).tolist() == [True]


def test_front_facing_perspective_differs_from_parallel():
    # a face seen from in front by a nearby eye can be edge-on or back for parallel projectors
    wall = np.array([[[1.0, 0, -5], [1, 1, -5], [1, 0, -6]]])   # in the plane x = 1
    normal = np.cross(wall[0, 1] - wall[0, 0], wall[0, 2] - wall[0, 0])
    assert normal.tolist() == [-1.0, 0.0, 0.0]     # facing -x, towards the eye at the origin
    assert front_facing(wall, [0, 0, 0, 1]).tolist() == [True]
    assert front_facing(wall, [0, 0, 1, 0]).tolist() == [False]   # edge-on to the -z projectors


def test_front_facing_cube_from_a_corner():
    # a convex object: seen from direction (1, 1, 1), exactly the three faces +x, +y, +z
    vertices, faces = cube()
    triangles = vertices[faces]
    visible = front_facing(triangles, [5, 5, 5, 1])
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    assert visible.sum() == 6
    assert np.all(normals[visible].max(axis=1) > 0) and np.all(normals[visible].min(axis=1) == 0)
    # from along an axis: the one face (two triangles) towards it
    assert front_facing(triangles, [0, 0, 1, 0]).sum() == 2


def test_front_facing_with_centre_of_projection():
    # the test fed with camera.projection.centre_of_projection (oblique: see the next test)
    vertices, faces = cube()
    triangles = vertices[faces]
    camera_from_world = look_at([0, 0, 4], [0, 0, 0])
    for projection in (perspective(60, 1, 0.1, 10), orthographic(1, 1, 0.1, 10)):
        centre = centre_of_projection(projection @ camera_from_world)
        visible = front_facing(triangles, centre)
        normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
        assert np.all(normals[visible][:, 2] > 0), "only the +z face is seen from +z"
        assert visible.sum() == 2


def test_front_facing_oblique_at_90_degrees_is_orthographic():
    vertices, faces = cube()
    projection = oblique(1, 1, 0.1, 10, angle_deg=90)
    np.testing.assert_array_equal(projection, orthographic(1, 1, 0.1, 10))
    centre = centre_of_projection(projection @ look_at([0, 0, 4], [0, 0, 0]))
    assert front_facing(vertices[faces], centre).sum() == 2


def test_front_facing_oblique_sees_a_side_face():
    # cavalier projectors reach the sides: with receding lines up-right the +x and +y faces show
    vertices, faces = cube()
    triangles = vertices[faces]
    centre = centre_of_projection(oblique(1, 1, 0.1, 10, angle_deg=45, direction_deg=45)
                                  @ look_at([0, 0, 4], [0, 0, 0]))
    visible = front_facing(triangles, centre)
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    seen = {tuple(np.sign(n).astype(int)) for n in normals[visible]}
    assert (0, 0, 1) in seen and len(seen) == 3


def test_front_facing_degenerate_triangle_culled():
    collinear = np.array([[[0.0, 0, 0], [1, 1, 1], [2, 2, 2]]])
    assert front_facing(collinear, [0, 0, 5, 1]).tolist() == [False]


def test_front_facing_empty():
    assert front_facing(np.zeros((0, 3, 3)), [0, 0, 1, 1]).shape == (0,)


@settings(max_examples=examples(60), deadline=None)
@given(st.lists(st.lists(st.floats(-10, 10), min_size=3, max_size=3), min_size=3, max_size=3),
       st.lists(st.floats(-20, 20), min_size=3, max_size=3))
def test_front_facing_flips_with_the_winding(corners, eye):
    triangle = np.array([corners])
    eye = np.append(eye, 1.0)
    normal = np.cross(triangle[0, 1] - triangle[0, 0], triangle[0, 2] - triangle[0, 0])
    side = (eye[:3] - triangle[0, 0]) @ normal
    assume(abs(side) > 1e-6)
    assert front_facing(triangle, eye)[0] == (side > 0)
    assert front_facing(triangle[:, ::-1], eye)[0] == (side < 0)


@pytest.mark.parametrize("triangles, centre, name", [
    (np.full((1, 3, 3), np.nan), [0, 0, 1, 1], "triangles"),
    (FLOOR, [0, 0, np.inf, 1], "centre_of_projection"),
    (FLOOR, [0, 0, np.nan, 0], "centre_of_projection"),
    (FLOOR[0], [0, 0, 1, 1], "triangles"),
    (np.zeros((1, 3, 2)), [0, 0, 1, 1], "triangles"),
    (FLOOR, [0, 0, 1], "centre_of_projection"),
    (FLOOR, "eye", "centre_of_projection"),
])
def test_front_facing_bad_input(triangles, centre, name):
    with pytest.raises(InvalidInputError, match=f"^{name}"):
        front_facing(triangles, centre)


def test_front_facing_mesh_cube_from_a_corner():
    vertices, faces = cube()
    expected = front_facing(vertices[faces], [5, 5, 5, 1])
    np.testing.assert_array_equal(front_facing_mesh(vertices, faces, [5, 5, 5, 1]), expected)
    assert front_facing_mesh(vertices, faces, [5, 5, 5, 1]).sum() == 6


@settings(max_examples=examples(60), deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(-8, 8), st.sampled_from([0.0, 1.0]))
def test_front_facing_mesh_equals_front_facing(seed, scale, w):
    # bit for bit, including faces seen almost edge-on: the eye on a face's plane, nudged
    rng = np.random.default_rng(seed)
    vertices = rng.normal(size=(30, 3)) * 10.0 ** scale
    faces = rng.integers(0, 30, (200, 3))
    eye = np.append(vertices[faces[0, 0]] * w + rng.normal(size=3) * 1e-9, w)
    np.testing.assert_array_equal(front_facing_mesh(vertices, faces, eye),
                                  front_facing(vertices[faces], eye))


@pytest.mark.parametrize("faces", [np.array([[0, 1, 3]]), np.array([[0, 1]]),
                                   np.array([[0.0, 1, 2]]), np.array([[-1, 1, 2]])])
def test_front_facing_mesh_bad_faces(faces):
    with pytest.raises(InvalidInputError, match="^faces: expected a Tx3 array of vertex indices"):
        front_facing_mesh(FLOOR[0], faces, [0, 0, 1, 1])
