"""Scene documents shared by the loader's tests and the hostile corpus (tests/hostile/corpus.py).

A document is the structure that ``parse_scene`` reads (what ``json.loads`` or ``tomllib.loads``
gives); :func:`toml_text` spells one as a TOML file, so that a test's TOML and JSON files are the
same scene written twice, and :func:`doubling` is the instancing chain that doubles the drawn
meshes at each link (the limit on drawn occurrences).
"""
from __future__ import annotations

import json


def toml_text(document: dict) -> str:
    """``document`` written as TOML: one ``[table]`` a section, blank lines between them.

    A section of plain values is one ``[section]`` table, a section of tables (``meshes``,
    ``materials``) one ``[section.key]`` table each, a list of tables (``nodes``, ``lights``) one
    ``[[section]]`` each. A value is written as JSON writes it, which TOML reads as the same
    number, string, boolean or list of them; a table inside a value (a transform step) is not
    written (TOML spells it otherwise).

    >>> print(toml_text({"image": {"width": 4}, "meshes": {"m": {"size": 2.0}},
    ...                  "nodes": [{"name": "a"}]}), end="")
    [image]
    width = 4
    <BLANKLINE>
    [meshes.m]
    size = 2.0
    <BLANKLINE>
    [[nodes]]
    name = "a"
    """
    tables = []
    for section, value in document.items():
        if isinstance(value, list):
            tables += [(f"[[{section}]]", item) for item in value]
        elif value and all(isinstance(item, dict) for item in value.values()):
            tables += [(f"[{section}.{key}]", item) for key, item in value.items()]
        else:
            tables.append((f"[{section}]", value))
    return "\n".join(header + "\n" + "".join(f"{key} = {_toml_value(item)}\n"
                                             for key, item in table.items())
                     for header, table in tables)


def _toml_value(value) -> str:
    text = json.dumps(value)
    assert "{" not in text, f"a table inside a value is not written as TOML: {text}"
    return text


def doubling(links: int, mesh: str) -> list:
    """Nodes where n_k draws n_(k-1) twice (instancing): 2^links - 1 drawn meshes ``mesh``.

    >>> [node["name"] for node in doubling(2, "sq")]
    ['n0', 'n1', 'a1', 'b1']
    """
    nodes = [{"name": "n0", "mesh": mesh}]
    for k in range(1, links):
        nodes += [{"name": f"n{k}"}, {"name": f"a{k}", "parent": f"n{k}", "instance": f"n{k - 1}"},
                  {"name": f"b{k}", "parent": f"n{k}", "instance": f"n{k - 1}"}]
    return nodes
