"""Reporting: the HTML report and the text accuracy reports read from the records.

The pages (``report``, ``operator_report``), the charts and trends, the accuracy tables, the
pictures (``images``), and the measured comparisons the course asks for (``scaling``,
``hsr_costs``).
"""
