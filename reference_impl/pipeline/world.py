"""The pipeline's first stages: the modelling transform (object -> world) of every mesh
instance, and the corner values of Gouraud and Phong faces (SHADE-02/03), lit in world space.

What a flat or unlit face shows is computed later, for the faces seen
(``reference_impl.pipeline.shading``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reference_impl import limits
from reference_impl.errors import InvalidInputError
from reference_impl.geometry.transforms import to_homogeneous
from reference_impl.pipeline.illumination import corner_values_of
from reference_impl.scene.graph import Instance, instances
from reference_impl.scene.model import SHADING_MODES, Scene

# Vertices transformed at once: a multiple of 3, the rows of one stack (see stacked_product).
VERTICES_PER_BLOCK = 3 << 14

# World coordinates beyond this would overflow the products of the viewing and projection
# transforms (about 1e308 in double precision); within it every stage stays finite.
MAX_COORDINATE = limits.MAX_COORDINATE


@dataclass
class WorldTriangles:
    """Every triangle of the scene in world space, with what the framebuffer needs of it.

    What a flat or unlit face shows, one colour and one normal, is computed on demand for the
    faces that win a pixel (:class:`FaceShading`): lighting every face of a fine mesh, most of
    them hidden or smaller than a pixel, then copying the result to its corners, would be the
    pipeline's largest cost. Gouraud and Phong faces carry corner values, computed here. The
    corners themselves are gathered for the faces that need them only (:meth:`corners_of`).
    """
    vertices: np.ndarray         # (V, 3) world positions of the vertices of every mesh instance
    vertex_index: np.ndarray     # (T, 3) each corner's row in ``vertices``
    ids: np.ndarray              # (T,) instance id (its index in ``instances(scene)``)
    shading: np.ndarray          # (T,) index into SHADING_MODES of the node's shading
    alpha: np.ndarray            # (T,) the course's t = 1 - transparency (1: opaque)
    corner_values: np.ndarray | None   # (T, 3, 11) for Gouraud/Phong/textured faces (else 0):
                                 # linear RGB (for a textured material only the part the texel
                                 # multiplies), shading normal, emission + specular added after
                                 # the texel, texture coordinates; None if no face needs them
    faces: np.ndarray | None = None    # (T,) each triangle's index in its mesh's faces (None:
                                 # not known, for triangles made in code by a test)

    def corners_of(self, faces) -> np.ndarray:
        """(N, 3, 3) world corners of ``faces``."""
        return self.vertices.take(self.vertex_index.take(faces, axis=0), axis=0)

    def corner_columns(self, faces) -> list[list[np.ndarray]]:
        """The world corners of ``faces`` as nine contiguous (N,) columns, ``[corner][axis]``:
        the layout in which numpy computes fastest, gathered a coordinate at a time (a fine
        mesh's (N, 3, 3) corners, gathered and then read across, took three times longer)."""
        index = self.vertex_index.take(faces, axis=0)
        axes = [np.ascontiguousarray(self.vertices[:, axis]) for axis in range(3)]
        return [[column.take(index[:, corner]) for column in axes] for corner in range(3)]

    def normals(self, faces) -> np.ndarray:
        """Unit face normals (counter-clockwise = front) of ``faces``."""
        return unit_normals(self.corners_of(faces))


def unit_normals(corners):
    """Unit normals of (T, 3, 3) counter-clockwise corners of faces with an area.

    >>> unit_normals(np.array([[[0, 0, 0], [2, 0, 0], [0, 2, 0]]], float)).tolist()
    [[0.0, 0.0, 1.0]]
    """
    cross, length = _cross(corners)
    return cross / length[:, None]


def _cross(corners):
    """(c1 - c0) x (c2 - c0) of (T, 3, 3) corners scaled by its largest component (T, 3), and
    its length: :func:`cross_of_columns` on their columns."""
    cross, length = cross_of_columns(*([corners[:, corner, axis] for axis in range(3)]
                                       for corner in range(3)))
    return np.stack(cross, axis=1), length


def cross_of_columns(c0, c1, c2):
    """(c1 - c0) x (c2 - c0) scaled by its largest component, and its length, of corners given
    as three columns each (x, y, z): np.cross's products, and the length summed as
    np.linalg.norm sums (bit for bit, tested), without a reduction over an axis of 3, ten times
    slower.

    >>> cross, length = cross_of_columns(*np.array([[[0.], [0], [0]], [[2], [0], [0]],
    ...                                             [[0], [2], [0]]]))
    >>> [c.tolist() for c in cross], length.tolist()
    ([[0.0], [0.0], [1.0]], [1.0])
    """
    ax, ay, az = (c1[axis] - c0[axis] for axis in range(3))
    bx, by, bz = (c2[axis] - c0[axis] for axis in range(3))
    cross = [ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx]
    # Scaled by the largest component first: the squared length of a cross product of
    # large (1e99) or tiny (1e-170) edges would overflow or underflow.
    largest = np.maximum(np.maximum(np.abs(cross[0]), np.abs(cross[1])), np.abs(cross[2]))
    cross = [np.divide(c, largest, out=np.zeros_like(c), where=largest > 0) for c in cross]
    return cross, np.sqrt(cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2])


def stacked_product(rows, matrix):
    """``rows @ matrix.T`` for (N, 4) rows, three rows to a stack: numpy's stacked product
    computes each row exactly as for the (T, 3, 4) corners of triangles (bit for bit, tested),
    where one (N, 4) product goes to the threaded BLAS, which on this busy 2-core machine spent
    30 times more CPU on it.

    >>> stacked_product(np.array([[1.0, 2, 3, 1]]), np.eye(4)[[1, 0, 2, 3]]).tolist()
    [[2.0, 1.0, 3.0, 1.0]]
    """
    count, whole = len(rows), len(rows) - len(rows) % 3
    out = np.empty((count, len(matrix)))
    np.matmul(rows[:whole].reshape(-1, 3, rows.shape[1]), matrix.T,
              out=out[:whole].reshape(-1, 3, len(matrix)))
    if whole < count:        # the last one or two rows, in a stack of three padded with zeros
        last = np.zeros((1, 3, rows.shape[1]))
        last[0, :count - whole] = rows[whole:]
        out[whole:] = (last @ matrix.T)[0, :count - whole]
    return out


def _transformed(points, target_from_source):
    """(V, 3) points through a 4x4 homogeneous transform, divided by w.

    In blocks (their temporaries stay in the cache), into a Fortran-ordered result: each
    coordinate contiguous, as front_facing_mesh reads them.
    """
    out = np.empty((len(points), 3), order="F")
    if np.array_equal(target_from_source[:, :3], np.eye(4)[:, :3]):
        # A translation (or none, a node's most common transform): each coordinate's product
        # terms are exact, x and zeros, so the sum x + t is rounded once whatever the order of
        # the sum (bit for bit, a zero's sign aside).
        for axis in range(3):        # (into each contiguous column: three times faster)
            np.add(points[:, axis], target_from_source[axis, 3], out=out[:, axis])
        return out
    # An affine transform (the scene graph's) leaves w = 1 exactly: no division needed.
    affine = np.array_equal(target_from_source[3], [0, 0, 0, 1])
    for at in range(0, len(points), VERTICES_PER_BLOCK):
        block = stacked_product(to_homogeneous(points[at:at + VERTICES_PER_BLOCK],
                                               check_input=False), target_from_source)
        if affine:
            out[at:at + VERTICES_PER_BLOCK] = block[:, :3]
        else:
            np.divide(block[:, :3], block[:, 3:], out=out[at:at + VERTICES_PER_BLOCK])
    return out


def world_triangles(scene: Scene, eye: np.ndarray,
                    found: list[Instance] | None = None) -> WorldTriangles:
    """Modelling transform; illumination at the corners for Gouraud and Phong (SHADE-02/03).

    ``eye`` is the homogeneous centre of projection; the view vector of a face points to it.
    Flat and unlit faces are lit later, for those seen (:class:`FaceShading`). ``found``: the
    scene's instances, when the caller has them (default: ``instances(scene)``).

    >>> from reference_impl.scene.examples import one_triangle
    >>> world = world_triangles(one_triangle(), np.array([0, 0, 1.0, 0]))
    >>> world.vertex_index.tolist(), world.ids.tolist(), world.corner_values is None
    ([[0, 1, 2]], [0], True)
    """
    parts, offset = [], 0
    for instance in instances(scene) if found is None else found:
        mesh, material = scene.meshes[instance.mesh], scene.materials[instance.material]
        vertices = _transformed(mesh.vertices, instance.world_from_object)
        faces = mesh.faces
        # Every vertex within bounds, or else every corner (a vertex no face uses may lie
        # beyond). A NaN is not <= anything, so it is refused too. (Largest and smallest, not
        # abs: no temporary array of every coordinate.)
        if not (np.maximum(vertices.max(initial=0), -vertices.min(initial=0)) <= MAX_COORDINATE
                or np.all(np.abs(vertices.take(faces, axis=0)) <= MAX_COORDINATE)):
            raise InvalidInputError(f"node {'/'.join(instance.path)}: mesh {instance.mesh!r} has "
                                    f"world coordinates beyond {MAX_COORDINATE:g} (or not finite)")
        values, face_index = None, None
        if instance.shading in ("gouraud", "phong") or material.texture is not None:
            # Degenerate faces are dropped here (they would count in the vertex normals);
            # elsewhere they are culled with the back faces (front_facing_mesh: no normal).
            corners = vertices.take(faces, axis=0)      # (take: twice as fast as [faces])
            cross, length = _cross(corners)
            keep = length > 0
            faces, corners = faces[keep], corners[keep]
            face_index = np.flatnonzero(keep)
            values = corner_values_of(scene, instance, corners, cross[keep] / length[keep, None],
                                    faces, eye)
        count = len(faces)      # (per-face constants as read-only views: nothing to write)
        parts.append((vertices, faces + offset if offset else faces, values,
                      np.broadcast_to(np.int64(instance.id), (count,)),
                      np.broadcast_to(np.int64(SHADING_MODES.index(instance.shading)), (count,)),
                      np.broadcast_to(1.0 - material.transparency, (count,)),
                      np.arange(count) if face_index is None else face_index))
        offset += len(vertices)
    if not parts:
        return WorldTriangles(np.zeros((0, 3)), np.zeros((0, 3), np.int64), np.zeros(0, np.int64),
                              np.zeros(0, np.int64), np.zeros(0), None, np.zeros(0, np.int64))
    columns = list(zip(*parts))

    def joined(i):
        return columns[i][0] if len(parts) == 1 else np.concatenate(columns[i])

    corner_values = None
    if any(values is not None for values in columns[2]):
        corner_values = np.concatenate([np.zeros((len(faces), 3, 11)) if values is None
                                        else values for faces, values in zip(columns[1],
                                                                             columns[2])])
    return WorldTriangles(joined(0), joined(1), joined(3), joined(4), joined(5), corner_values,
                          joined(6))
