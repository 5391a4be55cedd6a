"""Divergence rules of the 2D cases: which disagreements a documented convention explains.

Where the reference and an oracle follow different conventions (a closed window against
shapely's Point, a strict point test against skimage's closed polygon, the course's ``e > 0``
against skimage's ``d >= 0``), a case counts each disagreement under the rule that explains it
and fails on any other. A rule here is a small function of the inputs and of the two sides'
answers, decided independently of both sides where it can be (exact arithmetic, integer
geometry), and each comes with the prediction that makes it strict: a rule must excuse only
what its convention predicts, so that a reference that changed convention fails too.

One module a chapter: :mod:`~conformance.rules.clipping` (CLIP-01..05),
:mod:`~conformance.rules.fill` (FILL-01..05), :mod:`~conformance.rules.lines` (LINE-01..02,
CIRC-01..02), :mod:`~conformance.rules.antialiasing` (the definitions the AA-02/03/06 estimators
are checked against). Each rule is unit-tested in ``tests/conformance/rules/``.
"""
