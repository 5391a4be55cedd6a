"""Reporting: the HTML report and the text accuracy reports read from the records.

The pages (``report`` writes them: ``index_page``, ``case_page``, ``accuracy_pages``,
``agreement_pages``, ``operator_report``; Jinja2 templates in ``templates/``, the environment in
``templating``), the charts and trends, the accuracy tables, the pictures (``images``), and the
measured comparisons the course asks for (``scaling``, ``hsr_costs``).
"""
