"""Mutants of hidden-surface removal (HSR): culling, the Z-buffer, and the course's chapter
(painter, BSP tree, Warnock, Watkins, scan-line Z-buffer: killed by ``cases/hsr_chapter``)."""
from conformance.mutants import Mutant

B, Z = "reference_impl/visibility/backface.py", "reference_impl/visibility/zbuffer.py"
MUTANTS = [
    Mutant("HSR-01-culling-disabled", "HSR-01", B,
           "+ (eye[2] - eye[3] * z0) * normal_z, 0, out=seen",
           "+ (eye[2] - eye[3] * z0) * normal_z, -np.inf, out=seen",
           "backface culling disabled: every face is drawn"),
    Mutant("HSR-01-culling-inverted", "HSR-01", B,
           "np.greater((eye[0] - eye[3] * x0) * normal_x",
           "np.less((eye[0] - eye[3] * x0) * normal_x",
           "front faces culled instead of back faces"),
    Mutant("HSR-01-eye-at-origin", "HSR-01", B,
           "np.greater((eye[0] - eye[3] * x0) * normal_x + (eye[1] - eye[3] * y0) * normal_y\n"
           "                   + (eye[2] - eye[3] * z0) * normal_z",
           "np.greater((eye[0] - x0) * normal_x + (eye[1] - y0) * normal_y\n"
           "                   + (eye[2] - z0) * normal_z",
           "the view vector always from a finite eye (wrong for parallel projections)"),
    Mutant("HSR-07-top-left-inverted", "HSR-07", Z,
           "return (e > 0) | ((e == 0) & rule)",
           "return (e > 0) | ((e == 0) & ~rule)",
           "a centre on an edge goes to bottom and right edges instead of top and left"),
    Mutant("HSR-07-pixel-centre", "HSR-07", Z,
           "e = part - slope * ((column + 0.5) - at)",
           "e = part - slope * ((column + 0.0) - at)",
           "columns covered as if sampled at their left border instead of their centre"),
    Mutant("HSR-07-affine-depth", "HSR-07", Z,
           "return (lam[0] * d[0] + lam[1] * d[1] + lam[2] * d[2]) / (\n"
           "        lam[0] * i[0] + lam[1] * i[1] + lam[2] * i[2])",
           "return lam[0] * d[0] / i[0] + lam[1] * d[1] / i[1] + lam[2] * d[2] / i[2]",
           "depth interpolated linearly in screen space (not perspective-correct)"),
    Mutant("HSR-07-farthest-wins", "HSR-07", Z,
           "before = depth_buffer[pixel]\n        np.minimum.at(depth_buffer, pixel, depth)\n"
           "        win = np.flatnonzero((depth == depth_buffer[pixel]) & (depth < before))",
           "before = np.where(np.isinf(depth_buffer[pixel]), -np.inf, depth_buffer[pixel])\n"
           "        depth_buffer[pixel] = before\n        np.maximum.at(depth_buffer, pixel, depth)\n"
           "        win = np.flatnonzero((depth == depth_buffer[pixel]) & (depth > before))",
           "the depth test keeps the farthest fragment"),

]

P, BSP = "reference_impl/visibility/painter.py", "reference_impl/visibility/bsp.py"
W, WK = "reference_impl/visibility/warnock.py", "reference_impl/visibility/watkins.py"
S, POLY = "reference_impl/visibility/scanline_zbuffer.py", "reference_impl/visibility/polygons.py"
MUTANTS += [
    Mutant("HSR-02-sort-nearest-first", "HSR-02", P,
           "everything = sorted(pieces, key=lambda piece: -piece.hi[2])",
           "everything = sorted(pieces, key=lambda piece: piece.hi[2])",
           "the depth sort puts the nearest polygon first (painted first, then covered)",
           equivalent="the Newell tests and moves reorder any initial list (a polygon that "
                      "may hide another moves behind it, a cycle is split), so the image is "
                      "the same; only the number of moves grows (measured on the cases' "
                      "scenes: no pixel differs)"),
    Mutant("HSR-02-newell-roles-swapped", "HSR-02", P,
           "np.all(planes.side(table.source[candidates, None], p.points[None]) >= 0, axis=1),",
           "np.all(planes.side(p.source, table.points[candidates]) >= 0, axis=1),",
           "test 3 asked the other way round: Q behind P's plane (which lets Q go first) taken "
           "as proof that P may be painted before Q"),
    Mutant("HSR-02-test3-strict", "HSR-02", P,
           "np.all(planes.side(table.source[candidates, None], p.points[None]) >= 0, axis=1),",
           "np.all(planes.side(table.source[candidates, None], p.points[None]) > 0, axis=1),",
           "test 3 strict: a P touching Q's plane (a shared vertex) is not seen behind it"),
    Mutant("HSR-02-test4-inequality", "HSR-02", P,
           "np.all(planes.side(p.source, table.points[candidates]) <= 0, axis=1)]",
           "np.all(planes.side(p.source, table.points[candidates]) < 0, axis=1)]",
           "test 4 strict: a Q touching P's plane (a shared vertex) is not seen in front of it"),
    Mutant("HSR-02-splitting-disabled", "HSR-02", P,
           "    if not allow_split:\n        return False",
           "    if True:\n        return False",
           "no polygon is ever cut: a cyclic overlap or an interpenetration is painted whole"),
    Mutant("HSR-02-split-halves-swapped", "HSR-02", POLY,
           "    return (Piece(piece.source, np.array(behind), piece.cuts + ((*cut, False),)),",
           "    return (Piece(piece.source, np.array(behind), piece.cuts + ((-cut[0], -cut[1], "
           "-cut[2], False),)),",
           "the part behind a cutting plane keeps the pixels of the part in front"),
    Mutant("HSR-03-traversal-wrong-side", "HSR-03", BSP,
           "near, far = ((item.front, item.back) if eye_in_front(item, planes, eye)\n"
           "                     else (item.back, item.front))",
           "near, far = ((item.back, item.front) if eye_in_front(item, planes, eye)\n"
           "                     else (item.front, item.back))",
           "renderBSP draws the half-space of the observer first (the far one last)"),
    Mutant("HSR-03-eye-side-sign", "HSR-03", BSP,
           "return bool(ez - planes.a[t] * ex - planes.b[t] * ey - planes.c[t] * ew < 0)",
           "return bool(ez - planes.a[t] * ex - planes.b[t] * ey - planes.c[t] * ew > 0)",
           "the observer's side of a partition plane with the wrong sign"),
    Mutant("HSR-03-partition-sides-swapped", "HSR-03", BSP,
           "front, back = [members[ahead]], [members[behind]]",
           "front, back = [members[behind]], [members[ahead]]",
           "the partition puts the polygons in front of the plane in the back subtree"),
    Mutant("HSR-03-split-parts-swapped", "HSR-03", BSP,
           "            back.append(table.renumber([back_part]))\n"
           "            front.append(table.renumber([front_part]))",
           "            back.append(table.renumber([front_part]))\n"
           "            front.append(table.renumber([back_part]))",
           "the two parts of a straddling polygon go to the wrong half-spaces"),
    Mutant("HSR-03-front-to-back-not-reversed", "HSR-03", BSP,
           "paint(order[::-1] if front_to_back else order,",
           "paint(order,",
           "front to back painted as if back to front: the farthest piece ends on top"),
    Mutant("HSR-04-surrounding-not-in-front", "HSR-04", W,
           "if np.all(z[k].max() < z[others].min(axis=1)):",
           "if True:",
           "a polygon covering the quadrant fills it without checking it is in front"),
    Mutant("HSR-04-in-front-at-one-corner", "HSR-04", W,
           "if np.all(z[k].max() < z[others].min(axis=1)):",
           "if np.all(z[k].min() < z[others].min(axis=1)):",
           "the surrounding polygon's nearest corner compared instead of its farthest"),
    Mutant("HSR-04-pixel-stop-off-by-one", "HSR-04", W,
           "elif r1 - r0 == 1 and c1 - c0 == 1:",
           "elif r1 - r0 <= 2 and c1 - c0 <= 2:",
           "the subdivision stops at 2 x 2 pixels and resolves the block at one pixel"),
    Mutant("HSR-04-single-fills-quadrant", "HSR-04", W,
           "_draw(scene, buffers, int(triangles[0]), r0, r1, c0, c1, only_covered=True)",
           "_draw(scene, buffers, int(triangles[0]), r0, r1, c0, c1, only_covered=False)",
           "a single polygon in a quadrant fills the whole quadrant"),
    Mutant("HSR-05-crossings-ignored", "HSR-05", WK,
           "if crossings and len(start) > 1:",
           "if False and len(start) > 1:",
           "the points where two segments cross in depth are not added to the scan line"),
    Mutant("HSR-05-crossing-sign", "HSR-05", WK,
           "x = (z_lo[j] - z_lo[i]) / slope",
           "x = (z_lo[i] - z_lo[j]) / slope",
           "the crossing point of two segments computed with the wrong sign"),
    Mutant("HSR-05-test-at-interval-start", "HSR-05", WK,
           "middle = (ends[:-1] + ends[1:]) / 2",
           "middle = ends[:-1]",
           "the depth test made at an interval's start (a crossing, a tie) instead of inside"),
    Mutant("HSR-06-depth-test-reversed", "HSR-06", S,
           "nearer = depth < line_depth[cols]",
           "nearer = depth > line_depth[cols]",
           "the scan-line depth test keeps the farther fragment"),
    Mutant("HSR-06-line-buffer-not-reset", "HSR-06", S,
           "    for row in range(height):\n        line_depth = np.full(width, np.inf)",
           "    line_depth = np.full(width, np.inf)\n    for row in range(height):",
           "the one-line depth buffer is not cleared between scan lines"),
    Mutant("HSR-06-span-end-off-by-one", "HSR-06", S,
           "return t[keep], start[keep], end[keep] + 1",
           "return t[keep], start[keep], end[keep]",
           "each span loses its last pixel (a half-open end taken as closed)"),
]

# The other hidden-surface algorithms (HSR-02 to HSR-06), killed by conformance/cases/
# hidden_surface.py (each algorithm's picture against pyrender's).
P, T = "reference_impl/visibility/painter.py", "reference_impl/visibility/bsp.py"
W, K = "reference_impl/visibility/warnock.py", "reference_impl/visibility/watkins.py"
S = "reference_impl/visibility/scanline_zbuffer.py"
MUTANTS += [
    Mutant("HSR-02-no-split", "HSR-02", P,
           "return _painter(newell_order, paint, screen, inv_w, depth_over_w, width, height, split)",
           "return _painter(newell_order, paint, screen, inv_w, depth_over_w, width, height, False)",
           "the painter never splits: a cyclic overlap is painted in a wrong order"),
    Mutant("HSR-02-test-1-inverted", "HSR-02", P,
           "passes = [(p.hi[0] <= lo[:, 0]) | (hi[:, 0] <= p.lo[0]),",
           "passes = [(p.hi[0] >= lo[:, 0]) | (hi[:, 0] <= p.lo[0]),",
           "Newell's test 1 takes overlapping x extents for disjoint ones"),
    Mutant("HSR-03-near-first", "HSR-03", T,
           "first, last = (near, far) if front_to_back else (far, near)",
           "first, last = (far, near) if front_to_back else (near, far)",
           "renderBSP paints the eye's side first, then the far side over it"),
    Mutant("HSR-03-eye-side-inverted", "HSR-03", T,
           "return bool(ez - planes.a[t] * ex - planes.b[t] * ey - planes.c[t] * ew < 0)",
           "return bool(ez - planes.a[t] * ex - planes.b[t] * ey - planes.c[t] * ew > 0)",
           "the eye's side of a node's plane inverted"),
    Mutant("HSR-04-surrounder-nearest-corner", "HSR-04", W,
           "if np.all(z[k].max() < z[others].min(axis=1)):",
           "if np.all(z[k].min() < z[others].min(axis=1)):",
           "a surrounding polygon is taken as in front when its nearest corner is (not its "
           "farthest)"),
    Mutant("HSR-04-pixel-farthest", "HSR-04", W,
           "best = np.flatnonzero(depth == depth.min())",
           "best = np.flatnonzero(depth == depth.max())",
           "a one-pixel quadrant shows the farthest polygon"),
    Mutant("HSR-05-no-crossings", "HSR-05", K,
           "            crossings: bool = True) -> DepthBuffers:",
           "            crossings: bool = False) -> DepthBuffers:",
           "spans crossing in depth are not cut where they cross"),
    Mutant("HSR-05-farthest-span", "HSR-05", K,
           "visible = np.where(active.any(axis=1), np.argmin(depth, axis=1), -1)",
           "visible = np.where(active.any(axis=1), np.argmax(np.where(active, depth, -np.inf), axis=1), -1)",
           "each interval shows the farthest active span"),
    Mutant("HSR-06-span-end-dropped", "HSR-06", S,
           "return t[keep], start[keep], end[keep] + 1",
           "return t[keep], start[keep], end[keep]",
           "a span's last covered pixel is left out (half-open end off by one)"),
    Mutant("HSR-06-line-buffer-kept", "HSR-06", S,
           "    for row in range(height):\n        line_depth = np.full(width, np.inf)       # the depth buffer, one scan line long",
           "    line_depth = np.full(width, np.inf)\n    for row in range(height):",
           "the one-line depth buffer is not reset per scan line"),
]
