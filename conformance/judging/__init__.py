"""Judging: what a case measured against what its criterion allows.

The criteria and the one judge (``verdict``), the measurement a case returns, the metrics and
the classification of differing pixels they are read off (``metrics``, ``pixel_classes``,
``compare``, ``scene_checks``), and the statuses a case can end in.
"""
