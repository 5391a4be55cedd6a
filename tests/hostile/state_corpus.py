"""A corpus of damaged state and hostile command lines, each with its expected outcome.

Where tests/hostile/corpus.py feeds the loader hostile scenes, this corpus damages what the tool
keeps between runs (``history.sqlite``, ``history.jsonl``, ``results.json``, the folder itself)
and gives it command lines that fail: every entry names the damage (:attr:`Damage.build`, run on
a copy of a folder that one real run filled), the command then run (``{out}`` stands for that
folder) and what must come of it: the exit status, the lines on stderr (each a regular
expression, all of them and nothing else), and what the folder or stdout must hold afterwards
(:attr:`Damage.check`). Nothing blocks the next run: a healed state's command exits as a clean
one would.
"""
from __future__ import annotations

import json
import os
import re
import sqlite3
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

STATE_CASES = "tests.hostile.state_cases"
RUN = ["run", "--case-module", STATE_CASES, "--oracle", "skimage", "--algorithm", "MATH-05",
       "--out", "{out}", "--timeout", "60"]
TIGHT = "math-05-skimage-tight"
IDENTICAL = "math-05-skimage-identical"
MOVED = (r"conformance: warning: {out}/{name}: {why}; moved aside to "
         r"{name}\.damaged-\d{8}T\d{6}\.\d{6}Z, starting a fresh one")


@dataclass
class Damage:
    name: str
    category: str
    build: Callable[[Path], None]         # damages the folder (a copy of a filled one)
    argv: list[str]
    code: int
    stderr: list[str]                     # one regular expression a line, {out} filled in
    check: Callable[[Path, str], None] | None = None    # (folder, stdout) after the command
    read_only: bool = False               # the folder is made read-only for the command
    fresh: bool = False                   # the folder starts empty (no real run first)


def _nothing(folder: Path) -> None:
    pass


# ----------------------------------------------------------------------------- the store

def _truncate(folder: Path) -> None:
    path = folder / "history.sqlite"
    data = path.read_bytes()
    path.write_bytes(data[:len(data) // 2])


def _zero(folder: Path) -> None:
    path = folder / "history.sqlite"
    path.write_bytes(bytes(path.stat().st_size))


def _random(folder: Path) -> None:
    path = folder / "history.sqlite"
    path.write_bytes(os.urandom(path.stat().st_size))


def _dev_zero(folder: Path) -> None:
    (folder / "history.sqlite").unlink()
    os.symlink("/dev/zero", folder / "history.sqlite")


def _bad_index_entry(folder: Path) -> None:
    """One letter of a key in the index of case keys changed: the file reads as a database,
    its pages parse, only SQLite's integrity check sees that the index and the table differ."""
    path = folder / "history.sqlite"
    connection = sqlite3.connect(path)
    page = connection.execute("SELECT rootpage FROM sqlite_master WHERE name = "
                              "'case_results_key'").fetchone()[0]
    size = connection.execute("PRAGMA page_size").fetchone()[0]
    connection.close()
    data = bytearray(path.read_bytes())
    start = (page - 1) * size
    at = data.rindex(b"math-05", start, start + size)     # a key's text, at the page's end
    data[at] = ord("X")
    path.write_bytes(bytes(data))


def _healed_store(folder: Path, stdout: str) -> None:
    """The damaged store is beside a fresh one, which holds the run rebuilt from results.json
    and the run just made: the history goes on."""
    assert len(list(folder.glob("history.sqlite.damaged-*"))) == 1
    connection = sqlite3.connect(folder / "history.sqlite")
    runs = connection.execute("SELECT kind, complete FROM runs ORDER BY id").fetchall()
    connection.close()
    assert runs == [("conformance", 1), ("conformance", 1)], runs
    assert "report: " in stdout


def store_cases() -> list[Damage]:
    moved = MOVED.replace("{name}", "history.sqlite")
    cases = [("truncated", _truncate, r"database disk image is malformed"),
             ("zeroed", _zero, r"file is not a database"),
             ("random", _random, r"file is not a database"),
             ("dev_zero_link", _dev_zero, r"not a regular file"),
             ("bad_index_entry", _bad_index_entry, r"integrity check: .*")]
    out = [Damage(f"store_{name}", "store", build, RUN, 0,
                  [moved.replace("{why}", rf"damaged history store \({why}\)")], _healed_store)
           for name, build, why in cases]
    out.append(Damage("store_truncated_history_command", "store", _truncate,
                      ["history", "--out", "{out}"], 0,
                      [moved.replace("{why}", r"damaged history store \(database disk image "
                                              r"is malformed\)")],
                      lambda folder, stdout: _rebuilt_once(folder)))
    return out


def _rebuilt_once(folder: Path) -> None:
    connection = sqlite3.connect(folder / "history.sqlite")
    assert connection.execute("SELECT COUNT(*) FROM runs").fetchone() == (1,)
    connection.close()


# ----------------------------------------------------------------------------- the log

def _legacy_line(folder: Path) -> str:
    """The line a run of before the store appended to ``history.jsonl`` for the folder's run."""
    results = json.loads((folder / "results.json").read_text())
    run = results["run"]
    return json.dumps({"commit": run["commit"], "date": run["date"],
                       "duration_s": run["duration_s"],
                       "cases": {c["key"]: [c["status"], c["value"], c["seconds"]]
                                 for c in results["cases"]}}) + "\n"


def _truncate_last_line(folder: Path) -> None:
    text = _legacy_line(folder)
    (folder / "history.jsonl").write_text(text + text[:len(text) // 2])   # killed mid-line


def _not_utf8(folder: Path) -> None:
    (folder / "history.jsonl").write_bytes(b"\xff\xfe" + os.urandom(64))


def _healed_log(folder: Path, stdout: str) -> None:
    assert len(list(folder.glob("history.jsonl.damaged-*"))) == 1
    lines = (folder / "history.jsonl").read_text().splitlines()
    assert all(isinstance(json.loads(line)["cases"], dict) for line in lines)
    assert "report: " in stdout


def log_cases() -> list[Damage]:
    moved = MOVED.replace("{name}", "history.jsonl")
    return [Damage("log_truncated_last_line", "log", _truncate_last_line, RUN, 0,
                   # json's own words name the problem; which one depends on where the line
                   # was cut (inside a string, after a value...), so any is accepted.
                   [moved.replace("{why}", r"line 2 is not JSON \([A-Z][^()]+\)")], _healed_log),
            Damage("log_not_utf8", "log", _not_utf8, RUN, 0,
                   [moved.replace("{why}", r"not UTF-8 text \(byte 0\)")], _healed_log)]


# ----------------------------------------------------------------------------- the folder

READ_ONLY = (r"conformance: error: {out}: cannot write into this folder \(Read-only file "
             r"system\); choose another --out or make it writable")


def folder_cases() -> list[Damage]:
    return [Damage(f"read_only_{command}", "folder", _nothing, argv, 2, [READ_ONLY],
                   read_only=True)
            for command, argv in (("run", RUN), ("history", ["history", "--out", "{out}"]),
                                  ("report", ["report", "--out", "{out}"]))]


# ----------------------------------------------------------------------------- results.json

def _results(folder: Path) -> dict:
    return json.loads((folder / "results.json").read_text())


def _write_results(folder: Path, results: dict, reseal: bool) -> None:
    if reseal:                          # an edit that recomputed the checksums too
        from conformance.recording.records import seal
        for record in results["cases"]:
            seal(record)
    (folder / "results.json").write_text(json.dumps(results))


def _edit(key: str, reseal: bool, **fields):
    def build(folder: Path) -> None:
        results = _results(folder)
        record = next(r for r in results["cases"] if r["key"] == key)
        for name, value in fields.items():
            if "." in name:
                group, metric = name.split(".", 1)
                record[group][metric] = value
            else:
                record[name] = value
        _write_results(folder, results, reseal)
    return build


def _duplicate(folder: Path) -> None:
    results = _results(folder)
    results["cases"].append(dict(next(r for r in results["cases"] if r["key"] == TIGHT)))
    _write_results(folder, results, reseal=False)


def _rerun(key: str, why: str):
    def check(folder: Path, stdout: str) -> None:
        from conformance.recording.records import seal_problem
        assert re.search(rf"^resume: {key}: {why}; running it again$", stdout, re.M), stdout
        assert re.search(r"^resume: keeping 2 of 3 cases", stdout, re.M), stdout
        results = _results(folder)
        keys = [r["key"] for r in results["cases"]]
        assert len(keys) == len(set(keys)) == 3
        record = next(r for r in results["cases"] if r["key"] == key)
        assert record["status"] == "pass" and seal_problem(record) is None
    return check


def resume_cases() -> list[Damage]:
    resume = [*RUN, "--resume"]
    return [
        # The tampered record: a pass with a value far past its bound <= 1e-12.
        Damage("resume_pass_past_its_bound", "resume",
               _edit(TIGHT, True, value=12345, **{"metrics.error": 12345}), resume, 0, [],
               _rerun(TIGHT, "judged again from its values it is fail, not pass")),
        Damage("resume_value_edited_alone", "resume", _edit(TIGHT, True, value=12345), resume,
               0, [], _rerun(TIGHT, r"its value 12345 is not that of its metric error \(0\)")),
        Damage("resume_nan_marked_pass", "resume",
               _edit(IDENTICAL, True, value=None, value_note="nan", **{
                   "metrics.color.psnr": None, "metrics.color.psnr_note": "nan"}), resume, 0,
               [], _rerun(IDENTICAL, "judged again from its values it is fail, not pass")),
        Damage("resume_edit_without_checksum", "resume", _edit(TIGHT, False, value=12345),
               resume, 0, [], _rerun(TIGHT, r"its checksum does not match its content "
                                            r"\(edited since it was written\)")),
        Damage("resume_duplicate_key", "resume", _duplicate, resume, 0, [],
               _rerun(TIGHT, "its key appears twice")),
    ]


# ----------------------------------------------------------------------------- report

def _replace_results(document) -> Callable[[Path], None]:
    def build(folder: Path) -> None:
        (folder / "results.json").write_text(document if isinstance(document, str)
                                             else json.dumps(document))
    return build


def _with_case(**fields) -> dict:
    record = {"key": "k", "status": "pass", "algorithm": "MATH-05", "oracle": "skimage",
              "scene": "s", "metric": "error", "value": 0}
    return {"run": {"commit": "abc"}, "cases": [{**record, **fields}]}


MALFORMED_RESULTS = [
    ("not_json", "{\"run\": ", r"not strict JSON \(Expecting value: line 1 column 9 \(char 8\)\)"),
    ("nan_constant", "{\"run\": {}, \"cases\": [], \"x\": NaN}",
     r"not strict JSON \(the non-standard constant NaN\)"),
    ("a_list", [1, 2], r"the file: expected an object, got \[1, 2\]"),
    ("run_a_list", {"run": [], "cases": []}, r"run: expected an object, got \[\]"),
    ("no_cases", {"run": {}}, r"cases: expected a list, got None"),
    ("cases_an_object", {"run": {}, "cases": {"a": 1}}, r"cases: expected a list, got \{'a': 1\}"),
    ("case_a_number", {"run": {}, "cases": [1]}, r"cases\[0\]: expected an object, got 1"),
    ("key_a_number", _with_case(key=5), r"cases\[0\]\.key: expected a string, got 5"),
    ("criterion_a_string", _with_case(criterion="x"),
     r"cases\[0\]\.criterion: expected an object, got 'x'"),
    ("metrics_a_list", _with_case(metrics=[1]),
     r"cases\[0\]\.metrics: expected an object, got \[1\]"),
    ("images_a_list", _with_case(images=[1]),
     r"cases\[0\]\.images: expected an object, got \[1\]"),
    ("expect_of_numbers", _with_case(expect=[1]),
     r"cases\[0\]\.expect\[0\]: expected an object, got 1"),
    ("algorithm_a_number", _with_case(algorithm=5),
     r"cases\[0\]\.algorithm: expected a string, got 5"),
    ("oracles_a_list", {"run": {"oracles": [1]}, "cases": []},
     r"run\.oracles: expected an object, got \[1\]"),
    ("machine_a_string", {"run": {"machine": "x"}, "cases": []},
     r"run\.machine: expected an object, got 'x'"),
    ("changes_of_numbers", {"run": {"changes": [1]}, "cases": []},
     r"run\.changes\[0\]: expected an object, got 1"),
    ("value_a_string", _with_case(value="big"),
     r"cases\[0\]\.value: expected a finite number or null, got 'big'"),
    ("duplicate_key", {"run": {}, "cases": [_with_case()["cases"][0]] * 2},
     r"cases\[1\]\.key: 'k' appears twice \(first in cases\[0\]\)"),
]


def _two_pages(folder: Path, stdout: str) -> None:
    pages = sorted(p.name for p in (folder / "cases").glob("*.html"))
    assert pages == ["a-b-c8687a08.html", "a-b.html"], pages
    index = (folder / "index.html").read_text()
    assert 'href="cases/a-b.html"' in index and 'href="cases/a-b-c8687a08.html"' in index


def _edited_marked(folder: Path, stdout: str) -> None:
    index = (folder / "index.html").read_text()
    assert index.count('class="edited"') == 1, "only the edited record is marked"
    page = (folder / "cases" / f"{TIGHT}.html").read_text()
    assert "its checksum does not match its content" in page


def report_cases() -> list[Damage]:
    cases = [Damage(f"report_{name}", "report", _replace_results(document),
                    ["report", "--out", "{out}"], 2,
                    [rf"conformance: error: {{out}}/results\.json: {why}"])
             for name, document, why in MALFORMED_RESULTS]
    two_keys = {"run": {}, "cases": [_with_case(key="a b")["cases"][0],
                                     _with_case(key="a-b")["cases"][0]]}
    cases.append(Damage("report_keys_equal_after_slugging", "report",
                        _replace_results(two_keys), ["report", "--out", "{out}"], 0, [],
                        _two_pages, fresh=True))
    cases.append(Damage("report_marks_an_edited_record", "report",
                        _edit(TIGHT, False, reason="edited"), ["report", "--out", "{out}"], 0,
                        [], _edited_marked))
    return cases


# ----------------------------------------------------------------------------- command lines

def _directory(folder: Path) -> None:
    (folder / "picture.png").mkdir()


def _device_link(folder: Path) -> None:
    os.symlink("/dev/null", folder / "picture.png")


def _nothing_written(folder: Path, stdout: str) -> None:
    assert not (folder / "missing").exists()


RENDER = ["render", "cube", "--oracle", "reference", "--out"]


def command_cases() -> list[Damage]:
    module = ("run", "--case-module", "{module}", "--oracle", "skimage", "--out", "{out}")

    def with_module(name):
        return [part.replace("{module}", f"tests.hostile.{name}") for part in module]
    error = "conformance: error: "
    return [
        Damage("case_module_raises", "commands", _nothing, with_module("boom_cases"), 2,
               [error + r"--case-module tests\.hostile\.boom_cases: importing it raised "
                        r"RuntimeError: boom at boom_cases\.py:2; fix the module or leave it "
                        r"out"], fresh=True),
        Damage("case_module_exits", "commands", _nothing, with_module("exit_cases"), 2,
               [error + r"--case-module tests\.hostile\.exit_cases: the module called "
                        r"sys\.exit\(3\) while being imported; a case module must only "
                        r"declare cases"], fresh=True),
        Damage("case_module_missing", "commands", _nothing, with_module("no_such_cases"), 2,
               [error + r"--case-module tests\.hostile\.no_such_cases: no module named "
                        r"'tests\.hostile\.no_such_cases'; check the name and PYTHONPATH"],
               fresh=True),
        Damage("case_keys_equal_after_slugging", "commands", _nothing,
               with_module("slug_cases"), 2,
               [error + r"--case-module tests\.hostile\.slug_cases: importing it raised "
                        r"ValueError: case math-06-skimage-a-b registered twice \(the names "
                        r"'a b' and 'a-b' give the same key\); give one of them another "
                        r"name at registry\.py:\d+; fix the module or leave it out"],
               fresh=True),
        Damage("shard_zero", "commands", _nothing, ["run", "--shard", "0/2", "--out", "{out}"],
               2, [error + r"conformance run: argument --shard: expected i/n with 1 <= i <= n "
                           r"\(the i-th of n shards\), got '0/2' \(see `conformance run "
                           r"--help`\)"], fresh=True),
        Damage("unknown_option", "commands", _nothing, ["report", "--bogus"], 2,
               [error + r"conformance: unrecognized arguments: --bogus \(see `conformance "
                        r"--help`\)"], fresh=True),
        Damage("render_into_a_directory", "commands", _directory, [*RENDER, "{out}/picture.png"],
               2, [error + r"{out}/picture\.png: not a regular file \(a device, a folder or a "
                           r"pipe\); choose a file name"], fresh=True),
        Damage("render_onto_a_device_link", "commands", _device_link,
               [*RENDER, "{out}/picture.png"], 2,
               [error + r"{out}/picture\.png: not a regular file \(a device, a folder or a pipe\); "
                        r"choose a file name"], fresh=True),
        Damage("render_missing_parents", "commands", _nothing,
               [*RENDER, "{out}/missing/deeper/picture.png"], 2,
               [error + r"{out}/missing/deeper/picture\.png: the folder {out}/missing/deeper "
                        r"does not exist \(from {out}/missing on\); make it first"],
               _nothing_written, fresh=True),
        Damage("render_under_proc", "commands", _nothing, [*RENDER, "/proc/picture.png"], 2,
               [error + r"/proc/picture\.png: cannot write the file \(.+\); choose another "
                        r"--out"], fresh=True),
        Damage("control_characters_on_the_console", "commands", _nothing,
               ["run", "--case-module", STATE_CASES, "--oracle", "skimage", "--algorithm",
                "MATH-07", "--out", "{out}"], 1, [], _escaped, fresh=True),
    ]


def _escaped(folder: Path, stdout: str) -> None:
    assert "\x1b" not in stdout and "\x00" not in stdout
    assert "RuntimeError: bad \\x1b[2J\\x00 bytes" in stdout, stdout


def damage_corpus() -> list[Damage]:
    return [*store_cases(), *log_cases(), *folder_cases(), *resume_cases(), *report_cases(),
            *command_cases()]
