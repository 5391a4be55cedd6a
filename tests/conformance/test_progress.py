"""Progress: a bar with the case in hand and the time left on a terminal, plain lines elsewhere."""
from __future__ import annotations

import io
import re

from conformance.running.progress import Progress, line_status, on_a_terminal


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def _run(progress):
    with progress:
        progress.begin(3)
        progress.started("LINE-02/skimage/bresenham")
        progress.started("HSR-07/vtk/depth_cube")
        progress.finished("HSR-07/vtk/depth_cube", "[1/3] pass             HSR-07   vtk")
        progress.finished("LINE-02/skimage/bresenham", "[2/3] fail             LINE-02  skimage")


def test_progress_not_a_terminal_prints_one_plain_line_per_case():
    out = io.StringIO()
    _run(Progress(stream=out))
    assert out.getvalue() == ("[1/3] pass             HSR-07   vtk\n"
                              "[2/3] fail             LINE-02  skimage\n")


def test_progress_quiet_prints_nothing():
    out = _Terminal()
    _run(Progress(stream=out, quiet=True))
    assert out.getvalue() == ""


def test_progress_terminal_shows_the_case_in_hand_the_count_and_the_time_left():
    out = _Terminal()
    progress = Progress(stream=out, terminal=True)
    with progress:
        progress.begin(3)
        progress.started("LINE-02/skimage/bresenham")
        progress.bar.refresh()
        assert "LINE-02/skimage/bresenham" in out.getvalue() and "0/3" in out.getvalue()
        progress.finished("LINE-02/skimage/bresenham", "[1/3] fail             LINE-02  x")
        progress.bar.refresh()
    assert "\x1b[" in out.getvalue()                      # drawn for a terminal
    shown = re.sub(r"\x1b\[[0-9;?]*[a-zA-Z]", "", out.getvalue())
    assert "1/3 cases" in shown and "ETA" in shown
    assert "[1/3] fail             LINE-02  x" in shown     # what went wrong stays on screen
    assert progress.in_hand == []


def test_progress_terminal_keeps_passing_lines_off_the_screen():
    out = _Terminal()
    _run(Progress(stream=out, terminal=True))
    assert "[1/3] pass" not in out.getvalue() and "[2/3] fail" in out.getvalue()


def test_on_a_terminal_not_in_ci(monkeypatch):
    monkeypatch.setenv("CI", "true")
    assert not on_a_terminal(_Terminal())
    monkeypatch.delenv("CI")
    monkeypatch.setenv("TERM", "xterm")
    assert on_a_terminal(_Terminal())


def test_line_status_of_a_mutant_line():
    assert line_status("[12/80] survived ZBUF-01  ZBUF-01-depth-ties ...") == "survived"
