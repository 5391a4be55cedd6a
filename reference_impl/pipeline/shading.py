"""What each pixel shows: one colour and normal per flat or unlit face seen (SHADE-01), read off
tables; Gouraud colours and Phong's normals interpolated at each pixel of a smooth face
(SHADE-02/03), the texture looked up (SHADE-04).
"""
from __future__ import annotations

import numpy as np

from reference_impl.pipeline.illumination import lit, towards_viewer
from reference_impl.pipeline.world import WorldTriangles, cross_of_columns
from reference_impl.scene.graph import Instance, instances
from reference_impl.scene.model import SHADING_MODES, Scene
from reference_impl.shading.smooth import interpolate
from reference_impl.shading.texture import sample, screen_weights

GOURAUD = SHADING_MODES.index("gouraud")      # shading modes from here on interpolate corners


class FaceShading:
    """One colour (and the part added after a texel) and normal per flat or unlit face, for the
    faces seen only, by mesh instance.

    The illumination model is evaluated once per facet, at its centre (SHADE-01); an unlit face
    shows its base colour.

    >>> from reference_impl.pipeline.world import world_triangles
    >>> from reference_impl.scene.examples import one_triangle
    >>> eye = np.array([0, 0, 1.0, 0])
    >>> shading = FaceShading(one_triangle(), world_triangles(one_triangle(), eye), eye)
    >>> colours, added, normals = shading(np.array([0, 0]))    # lit once, shown twice
    >>> colours.tolist(), normals[0].tolist()
    ([[0.5, 0.25, 0.0], [0.5, 0.25, 0.0]], [0.0, 0.0, 1.0])
    """

    def __init__(self, scene: Scene, world: WorldTriangles, eye: np.ndarray,
                 found: list[Instance] | None = None):
        self.scene, self.world, self.eye = scene, world, eye
        self.instances = instances(scene) if found is None else found

    def __call__(self, faces, added=True):
        """(colours, added, normals) of world faces ``faces`` (N,), each (N, 3) (added: None
        unless asked for; only a texel needs it), each face lit once however often it shows."""
        seen = np.zeros(len(self.world.ids), bool)
        seen[faces] = True
        at = np.cumsum(seen).take(faces) - 1
        colours, extra, normals = self.values(np.flatnonzero(seen))
        return (colours.take(at, axis=0), extra.take(at, axis=0) if added else None,
                normals.take(at, axis=0))

    def tables(self, face_of, triangle, per_pixel, background):
        """The framebuffer's flat part at once, from tables of the faces seen.

        ``face_of`` (T + 1,) is the world face of each rasterised triangle, ``len(faces)`` for
        the background (the last row), ``triangle`` (P,) each pixel's triangle (-1 for the
        background), and ``per_pixel`` (F + 1,) marks the faces shaded pixel by pixel (their
        rows are left to them). Returns colour and normal tables (S + 1, 3) float32 of the S
        flat faces seen, the last row the background's (colour, zero normal), and each
        triangle's row in them (T + 1,).
        """
        shown = np.zeros(len(face_of), bool)
        shown[triangle] = True
        seen = np.zeros(len(per_pixel), bool)
        seen[face_of[shown]] = True
        seen &= ~per_pixel
        seen[-1] = True
        row = np.cumsum(seen).take(face_of) - 1       # (- 1 on the triangles, not every face)
        colours, _, normals = self.values(np.flatnonzero(seen[:-1]))
        colour_table, normal_table = (np.zeros((len(colours) + 1, 3), np.float32)
                                      for _ in range(2))
        colour_table[:-1], normal_table[:-1] = colours, normals
        colour_table[-1] = background
        return colour_table, normal_table, row

    def values(self, faces):
        """(colours, added, normals) (N, 3) of world faces ``faces`` (N,), increasing."""
        values = [np.empty((len(faces), 3)) for _ in range(3)]
        if not len(faces):
            return values
        which = self.world.ids[faces]
        single = bool(np.all(which == which[0]))      # (one mesh: no sort of its faces)
        for index in which[:1] if single else np.unique(which):
            mine = slice(None) if single else which == index
            for value, new in zip(values, self._shade(self.instances[int(index)], faces[mine])):
                value[mine] = new
        return values

    def _shade(self, instance, faces):
        material = self.scene.materials[instance.material]
        corners = self.world.corner_columns(faces)        # [corner][axis] (N,) columns
        cross, length = cross_of_columns(*corners)
        normals = np.stack([c / length for c in cross], axis=1)     # (unit_normals, by column)
        added = np.zeros_like(normals)
        if instance.shading == "unlit":
            colors = np.broadcast_to(np.asarray(material.color, float), normals.shape)
        else:      # the model once per facet, at its centre (SHADE-01), as mean(axis=1) sums
            centres = np.stack([(corners[0][axis] + corners[1][axis] + corners[2][axis]) / 3
                                for axis in range(3)], axis=1)
            to_viewer = towards_viewer(self.eye, centres) if material.specular > 0 else None
            colors, added = lit(centres, normals, to_viewer, material, self.scene.lights)
        return colors, added, normals


class Fragments:
    """Colours of fragments: clipped triangles (indices into ``attributes``) and their
    perspective-correct barycentric weights.

    >>> from reference_impl.pipeline.world import world_triangles
    >>> from reference_impl.scene.examples import one_triangle
    >>> from reference_impl.clip.homogeneous import VIEW_VOLUME_PLANES
    >>> from reference_impl.pipeline import camera_matrices
    >>> from reference_impl.pipeline.screen import screen_triangles
    >>> eye, scene = np.array([0, 0, 1.0, 0]), one_triangle(shading="gouraud")
    >>> world = world_triangles(scene, eye)
    >>> camera_from_world, ndc_from_camera = camera_matrices(scene.camera, 4, 4)
    >>> _, inv_w, _, attributes, faces = screen_triangles(
    ...     world, np.array([0]), camera_from_world, ndc_from_camera @ camera_from_world,
    ...     VIEW_VOLUME_PLANES, 4, 4)
    >>> fragments = Fragments(scene, world, faces, attributes, inv_w, eye, "perspective")
    >>> colours, normals = fragments.shade(np.array([0]), np.array([[0.2, 0.3, 0.5]]))
    >>> colours.round(6).tolist(), normals.tolist()   # the corners' colour, interpolated
    ([[0.5, 0.25, 0.0]], [[0.0, 0.0, 1.0]])
    """

    def __init__(self, scene, world, visible, attributes, inv_w, viewer, interpolation,
                 found: list[Instance] | None = None):
        self.scene, self.world, self.visible = scene, world, visible
        self.attributes, self.inv_w, self.viewer = attributes, inv_w, viewer
        self.affine = interpolation == "affine"
        found = instances(scene) if found is None else found
        self.materials = {i.id: scene.materials[i.material] for i in found}
        self.textured = {i: m.texture for i, m in sorted(self.materials.items())
                         if m.texture is not None}
        self.faces = FaceShading(scene, world, viewer, found)

    def per_pixel_faces(self) -> np.ndarray:
        """(F,) bool over the world faces: those shaded pixel by pixel (smooth or textured)."""
        smooth = self.world.shading >= GOURAUD
        if self.textured:
            smooth |= np.isin(self.world.ids, list(self.textured))
        return smooth

    def needs_weights(self, triangle) -> bool:
        """Whether shading these fragments uses their weights (smooth or textured faces)."""
        if self.textured or np.any(self.world.shading[self.visible] >= GOURAUD):
            return bool(np.any(self.world.shading[self.visible[triangle]] >= GOURAUD)
                        or np.any(np.isin(self.world.ids[self.visible[triangle]],
                                          list(self.textured))))
        return False

    def shade(self, triangle, weights):
        """(colours, shading normals) of fragments (N,) with weights (N, 3) (None will do
        where :meth:`needs_weights` says so)."""
        attributes, source = self.attributes, self.visible[triangle]
        shading = self.world.shading[source]
        # Unlit and flat faces show one colour and normal, computed once per face seen.
        flat = shading < GOURAUD
        textured = bool(self.textured)
        if flat.all():
            colours, added, normals = self.faces(source, textured)
        else:
            colours, added, normals = (np.zeros((len(triangle), 3)) for _ in range(3))
            colours[flat], added[flat], normals[flat] = self.faces(source[flat])
        smooth = np.flatnonzero(~flat)
        if len(smooth):
            values = interpolate(weights[smooth], attributes[triangle[smooth], :, 1:13])
            if self.affine:         # the course's spans: colours linear on the screen
                spans = screen_weights(weights[smooth], self.inv_w[triangle[smooth]])
                values[:, 0:3] = interpolate(spans, attributes[triangle[smooth], :, 1:4])
                values[:, 9:12] = interpolate(spans, attributes[triangle[smooth], :, 10:13])
            colours[smooth], added[smooth] = values[:, 0:3], values[:, 9:12]
            # Corner normals that cancel at a pixel leave no interpolated direction: the face's.
            length = np.linalg.norm(values[:, 3:6], axis=1, keepdims=True)
            normals[smooth] = np.where(length > 0, values[:, 3:6] / np.where(length > 0, length, 1),
                                       self.world.normals(source[smooth]))
            per_pixel = shading[smooth] == SHADING_MODES.index("phong")
            phong = smooth[per_pixel]
            colours[phong], added[phong] = self._phong(self.world.ids[source[phong]],
                                                       values[per_pixel, 6:9], normals[phong])
        for instance_id, texture in self.textured.items():
            mine = np.flatnonzero(self.world.ids[source] == instance_id)   # SHADE-04
            if not len(mine):
                continue
            mapping = (screen_weights(weights[mine], self.inv_w[triangle[mine]]) if self.affine
                       else weights[mine])
            uv = interpolate(mapping, attributes[triangle[mine], :, 13:15])
            colours[mine] = np.clip(colours[mine] * sample(texture, uv) + added[mine], 0, 1)
        return colours, normals

    def _phong(self, ids, points, normals):
        """SHADE-03: the illumination model at every pixel, with the interpolated normal."""
        colours, added = np.empty_like(points), np.empty_like(points)
        for instance_id in np.unique(ids):
            mine = ids == instance_id
            colours[mine], added[mine] = lit(points[mine], normals[mine],
                                              towards_viewer(self.viewer, points[mine]),
                                              self.materials[int(instance_id)],
                                              self.scene.lights)
        return colours, added
