"""JSON Schemas (draft 2020-12) of what the commands print with ``--json``.

One file per command, shipped with the package: ``plan.schema.json``,
``compare.schema.json``, ..., ``bench.schema.json`` (one line of ``navlab bench
--json``), ``simulate.schema.json`` (one run, or ``--trials``) and
``simulate-compare.schema.json`` (``--compare``). ``common.schema.json`` holds the
parts several commands share (a cell, a point, the ``map`` object, a search's
status). The files refer to each other with relative ``$ref`` s such as
``plan.schema.json#/$defs/result``; a validator resolves them against a registry
that holds every file under its file name (the ``referencing`` package, which comes
with ``jsonschema``; navlab itself needs neither)::

    >>> from navlab import schemas
    >>> "plan" in schemas.names() and "common" in schemas.names()
    True
    >>> schemas.schema("plan")["$defs"]["result"]["title"]
    'plan result'

and, with ``jsonschema`` installed (``pip install jsonschema``)::

    from jsonschema import Draft202012Validator
    from referencing import Registry, Resource

    registry = Registry().with_resources(
        (schemas.file_name(n), Resource.from_contents(schemas.schema(n)))
        for n in schemas.names())
    Draft202012Validator(schemas.schema("plan"), registry=registry).validate(output)

The documentation's JSON page (``docs/json.rst``) renders its field tables from these
files.
"""

from __future__ import annotations

import json
from importlib import resources
from typing import Any

__all__ = ["file_name", "names", "schema"]

_SUFFIX = ".schema.json"


def names() -> list[str]:
    """The schemas shipped, by name (``plan`` for ``plan.schema.json``), sorted.

    Examples
    --------
    >>> names()[:3]
    ['bench', 'common', 'compare']
    """
    folder = resources.files(__name__)
    return sorted(p.name[: -len(_SUFFIX)] for p in folder.iterdir()
                  if p.name.endswith(_SUFFIX))


def file_name(name: str) -> str:
    """The file of schema ``name``, the name its ``$ref`` s use: ``plan.schema.json``.

    Examples
    --------
    >>> file_name("simulate-compare")
    'simulate-compare.schema.json'
    """
    return name + _SUFFIX


def schema(name: str) -> dict[str, Any]:
    """The schema ``name`` (see :func:`names`) as a dict, read afresh from the package.

    Raises
    ------
    KeyError
        No schema of that name.

    Examples
    --------
    >>> schema("compare")["properties"]["results"]["items"]
    {'$ref': 'plan.schema.json#/$defs/result'}
    """
    path = resources.files(__name__) / file_name(name)
    if not path.is_file():
        raise KeyError(f"no JSON schema {name!r}; the schemas are {', '.join(names())}")
    out: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    return out
