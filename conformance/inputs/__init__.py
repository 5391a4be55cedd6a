"""The seeded inputs of the 2D cases: segments, polygons, points, images, radii.

Every generator takes its seed (and the window, box or span it draws around) as arguments and
draws from its own ``numpy.random.default_rng(seed)``, so that a case's input is a function of
the numbers its scene text names and nothing else; the seeds themselves are the case modules'
(``conformance/cases/*.py``), next to the cases that name them. One module a chapter of the
cases that use them, named as the divergence rules of :mod:`conformance.rules` are:
:mod:`~conformance.inputs.clipping` (windows, boxes, far segments),
:mod:`~conformance.inputs.fill` (polygons of three kinds, flood-fill images),
:mod:`~conformance.inputs.antialiasing` (the star scene, float segments) and
:mod:`~conformance.inputs.lines` (integer segments of seven kinds, radii pairs).

The order of the random draws is part of each generator's contract: a measured number in a
case's comment holds for exactly this sequence.
"""
