"""The JSON page's field tables, rendered from the schemas in ``navlab/schemas`` (issue 25).

``docs/json.rst`` writes, where a table goes::

    .. navlab-json-schema:: plan#/$defs/search plan
       :name: json-plan

and this extension renders one table (field, type, meaning) of the properties of each
object named, in order: ``plan`` is ``plan.schema.json``'s top level,
``plan#/$defs/search`` a part of it (a JSON pointer). A name that points to a list
renders the properties of its items; one that points to something other than an
object (``common#/$defs/cell``) is one row, named after its last part.

Only an object's own ``properties`` are listed (not those it takes in through
``allOf``), so that each idea is one table. A nested object written inline is listed
in the same table with dotted names (``totals.replans``; ``steps[].step`` for the
objects of a list); one the schema names with a ``$ref`` to a part with a ``title``
shows that title as its type, a link to the table that describes that part (its
targets, or ``:describes:``). A field the object does not always print says
``optional`` in the type column. The descriptions are Markdown-ish
text: ```code``` becomes a literal, everything else stays plain text.

:func:`covered` and :func:`all_properties` let the test suite check that the page
lists every property of every schema (``tests/docs/test_pages.py``).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, ClassVar, NamedTuple

from docutils import nodes
from docutils.parsers.rst import Directive, directives

SUFFIX = ".schema.json"


class Row(NamedTuple):
    """One row of a table: the field's (dotted) name, its type and its meaning.

    ``parts`` is the type in pieces, each with the schema part it names (for links).
    """

    field: str
    type: str
    meaning: str
    parts: tuple[tuple[str, str | None], ...] = ()


def _schema(name: str) -> dict[str, Any]:
    from navlab import schemas

    return schemas.schema(name)


def _pointer(doc: Any, pointer: str) -> Any:
    node = doc
    for part in pointer.lstrip("/").split("/") if pointer.strip("/") else []:
        part = part.replace("~1", "/").replace("~0", "~")
        node = node[int(part)] if isinstance(node, list) else node[part]
    return node


def split_target(target: str) -> tuple[str, str]:
    """``"plan#/$defs/search"`` -> ``("plan", "/$defs/search")``; ``"plan"`` -> ``("plan", "")``."""
    name, _, pointer = target.partition("#")
    return name, pointer


def resolve(target: str) -> Any:
    """The part of a schema a target names (``plan``, ``plan#/$defs/result``)."""
    name, pointer = split_target(target)
    return _pointer(_schema(name), pointer)


def _deref(name: str, ref: str) -> tuple[str, str, Any]:
    """Follow a ``$ref`` written in schema ``name``: (schema, pointer, the part)."""
    file, _, pointer = ref.partition("#")
    other = file[: -len(SUFFIX)] if file else name
    return other, pointer, _pointer(_schema(other), pointer)


#: a piece of a type column: its text, and the part it names (``"plan#/$defs/metrics"``),
#: which links to the table of that part, or None
Part = tuple[str, str | None]


def type_parts(name: str, s: Any) -> list[Part]:
    """The type column of subschema ``s`` of schema ``name``, in pieces (see :data:`Part`)."""
    if not isinstance(s, dict):
        return [("any", None)]
    if "$ref" in s:
        other, pointer, target = _deref(name, s["$ref"])
        if "title" in target:
            return [(str(target["title"]), f"{other}#{pointer}")]
        return type_parts(other, target)
    for key in ("anyOf", "oneOf"):
        if key in s:
            seen: list[list[Part]] = []
            for m in s[key]:
                p = type_parts(name, m)
                if p not in seen:
                    seen.append(p)
            return _joined(seen, " or ")
    types = s.get("type", "any")
    out: list[list[Part]] = []
    for t in types if isinstance(types, list) else [types]:
        if t == "array" and "prefixItems" in s:
            inner = _joined([type_parts(name, i) for i in s["prefixItems"]], ", ")
            out.append([("[", None), *inner, ("]", None)])
        elif t == "array" and isinstance(s.get("items"), dict):
            out.append([("array of ", None), *type_parts(name, s["items"])])
        elif t == "object" and isinstance(s.get("additionalProperties"), dict):
            out.append([("object of ", None), *type_parts(name, s["additionalProperties"])])
        else:
            out.append([(str(t), None)])
    return _joined(out, " or ")


def _joined(groups: list[list[Part]], sep: str) -> list[Part]:
    out: list[Part] = []
    for i, g in enumerate(groups):
        if i:
            out.append((sep, None))
        out += g
    return out


def type_text(name: str, s: Any) -> str:
    """The type column's text for subschema ``s`` of schema ``name``."""
    return "".join(text for text, _ in type_parts(name, s))


def _inline(s: Any) -> tuple[str, Any] | None:
    """A nested object written inline in ``s``: ("." and it) or ("[]." and the items)."""
    if not isinstance(s, dict) or "$ref" in s:
        return None
    if "properties" in s:
        return ".", s
    items = s.get("items")
    if isinstance(items, dict) and "$ref" not in items and "properties" in items:
        return "[].", items
    return None


def _object_rows(name: str, pointer: str, obj: dict[str, Any], prefix: str,
                 seen: set[tuple[str, str]]) -> list[Row]:
    rows = []
    required = set(obj.get("required", ()))
    for key, prop in obj.get("properties", {}).items():
        where = f"{pointer}/properties/{key.replace('~', '~0').replace('/', '~1')}"
        seen.add((name, where))
        parts = type_parts(name, prop) + ([] if key in required else [(", optional", None)])
        rows.append(Row(prefix + key, "".join(p for p, _ in parts),
                        str(prop.get("description", "")), tuple(parts)))
        nested = _inline(prop)
        if nested is not None:
            sep, inner = nested
            inner_pointer = where if sep == "." else where + "/items"
            rows += _object_rows(name, inner_pointer, inner, prefix + key + sep, seen)
    return rows


def rows(targets: list[str], seen: set[tuple[str, str]] | None = None) -> list[Row]:
    """The rows of a table of ``targets`` (see the module's docstring).

    ``seen`` collects ``(schema, pointer)`` of every property listed.
    """
    seen = set() if seen is None else seen
    out: list[Row] = []
    for target in targets:
        name, pointer = split_target(target)
        part = resolve(target)
        while "$ref" in part:
            name, pointer, part = _deref(name, part["$ref"])
        if "properties" not in part and isinstance(part.get("items"), dict):
            pointer, part = pointer + "/items", part["items"]
            while "$ref" in part:
                name, pointer, part = _deref(name, part["$ref"])
        if "properties" in part:
            out += _object_rows(name, pointer, part, "", seen)
        else:
            label = pointer.rstrip("/").rsplit("/", 1)[-1] or name
            parts = type_parts(name, {k: v for k, v in part.items() if k != "title"})
            out.append(Row(label, "".join(p for p, _ in parts),
                           str(part.get("description", "")), tuple(parts)))
    return out


def described(targets: list[str]) -> list[str]:
    """The schema parts a table of ``targets`` describes, as ``schema#pointer``.

    A target, after its ``$ref`` s (and for a list, its items'); a type that names one
    of them links to the table.
    """
    out = []
    for target in targets:
        name, pointer = split_target(target)
        part = resolve(target)
        out.append(f"{name}#{pointer}")
        while "$ref" in part:
            name, pointer, part = _deref(name, part["$ref"])
            out.append(f"{name}#{pointer}")
        if "properties" not in part and isinstance(part.get("items"), dict):
            pointer, part = pointer + "/items", part["items"]
            while "$ref" in part:
                name, pointer, part = _deref(name, part["$ref"])
                out.append(f"{name}#{pointer}")
    return out


def covered(targets: list[str]) -> set[tuple[str, str]]:
    """``(schema, pointer)`` of every property a table of ``targets`` lists."""
    seen: set[tuple[str, str]] = set()
    rows(targets, seen)
    return seen


def all_properties() -> set[tuple[str, str]]:
    """``(schema, pointer)`` of every property of every shipped schema."""
    from navlab import schemas

    found: set[tuple[str, str]] = set()

    def walk(name: str, node: Any, pointer: str) -> None:
        if isinstance(node, dict):
            for k, v in node.items():
                here = f"{pointer}/{k.replace('~', '~0').replace('/', '~1')}"
                if k == "properties" and isinstance(v, dict):
                    for p, sub in v.items():
                        where = f"{here}/{p.replace('~', '~0').replace('/', '~1')}"
                        found.add((name, where))
                        walk(name, sub, where)
                else:
                    walk(name, v, here)
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(name, v, f"{pointer}/{i}")

    for n in schemas.names():
        walk(n, schemas.schema(n), "")
    return found


_CODE = re.compile(r"`([^`]+)`")


def rst_text(text: str) -> str:
    """A description as reStructuredText: ```code``` a literal, the rest escaped."""
    out = []
    last = 0
    for m in _CODE.finditer(text):
        out.append(_escape(text[last:m.start()]))
        out.append(f"``{m.group(1)}``")
        last = m.end()
    out.append(_escape(text[last:]))
    return "".join(out)


def _escape(plain: str) -> str:
    return re.sub(r"([\\*|_`])", r"\\\1", plain)


def list_table(targets: list[str], name: str) -> str:
    """The table of ``targets`` written out as a ``list-table`` (what the directive renders).

    For a table the page must spell out in its source (``navlab warmup``'s, which
    ``tests/cli/test_warmup.py`` reads); ``tests/docs/test_pages.py`` checks that the
    page's copy is this text. ``python docs/_ext/navlab_json_schema.py warmup`` prints it.
    """
    lines = [".. list-table::", f"   :name: {name}", "   :header-rows: 1",
             "   :widths: 22 18 60", "", "   * - field", "     - type", "     - meaning"]
    for r in rows(targets):
        lines += [f"   * - ``{r.field}``", f"     - {rst_text(r.type)}",
                  f"     - {rst_text(r.meaning)}"]
    return "\n".join(lines) + "\n"


def _inline_nodes(text: str) -> list[nodes.Node]:
    out: list[nodes.Node] = []
    last = 0
    for m in _CODE.finditer(text):
        if m.start() > last:
            out.append(nodes.Text(text[last:m.start()]))
        out.append(nodes.literal(m.group(1), m.group(1)))
        last = m.end()
    if last < len(text):
        out.append(nodes.Text(text[last:]))
    return out


def _cell(*children: nodes.Node) -> nodes.entry:
    entry = nodes.entry()
    entry += nodes.paragraph("", "", *children)
    return entry


class json_type_ref(nodes.Inline, nodes.TextElement):  # a docutils node: lower case
    """A type that names a schema part: a link to its table once every table is known."""


class JsonSchemaTable(Directive):
    """``.. navlab-json-schema:: TARGET [TARGET ...]`` with ``:name:``: one field table.

    ``:describes: PART [PART ...]``: more schema parts this table describes (a type
    naming one links here), e.g. ``plan#/$defs/result`` for the plan tables.
    """

    required_arguments = 1
    optional_arguments = 20
    has_content = False
    option_spec: ClassVar[dict[str, Any]] = {"name": directives.unchanged_required,
                                             "describes": directives.unchanged,
                                             "widths": directives.positive_int_list}

    def run(self) -> list[nodes.Node]:
        """The table, with the ``:name:`` target other pages link to."""
        from navlab import schemas

        env = self.state.document.settings.env
        folder = Path(schemas.__file__).parent
        targets = list(self.arguments)
        extra = self.options.get("describes", "").split()
        for target in targets + extra:
            env.note_dependency(str(folder / (split_target(target)[0] + SUFFIX)))
        try:
            table_rows = rows(targets)
            parts = described(targets) + [f"{n}#{p}" for n, p in map(split_target, extra)]
            for target in extra:
                resolve(target)
        except (KeyError, IndexError, ValueError, TypeError) as e:
            raise self.error(f"navlab-json-schema {' '.join(targets)}: no such schema "
                             f"part ({e})") from None
        if "name" not in self.options:
            raise self.error("navlab-json-schema: give the table a :name: (json-...)")
        label = nodes.make_id(self.options["name"])
        tables = _tables(env)
        for part in parts:
            tables.setdefault(part, (env.docname, label))
        widths = self.options.get("widths", [22, 18, 60])
        if len(widths) != 3:
            raise self.error("navlab-json-schema: :widths: takes three numbers")
        table = nodes.table(classes=["colwidths-given", "navlab-json"])
        group = nodes.tgroup(cols=3)
        table += group
        for w in widths:
            group += nodes.colspec(colwidth=w)
        head = nodes.thead()
        group += head
        header = nodes.row()
        for title in ("field", "type", "meaning"):
            header += _cell(nodes.Text(title))
        head += header
        body = nodes.tbody()
        group += body
        for r in table_rows:
            row = nodes.row()
            row += _cell(nodes.literal(r.field, r.field))
            kinds: list[nodes.Node] = []
            for text, part in r.parts:
                kinds.append(nodes.Text(text) if part is None else
                             json_type_ref(text, text, part=part))
            row += _cell(*kinds)
            row += _cell(*_inline_nodes(r.meaning))
            body += row
        self.add_name(table)
        return [table]


def _tables(env: Any) -> dict[str, tuple[str, str]]:
    """``schema#pointer`` -> (document, table id), for every table read so far."""
    if not hasattr(env, "navlab_json_tables"):
        env.navlab_json_tables = {}
    out: dict[str, tuple[str, str]] = env.navlab_json_tables
    return out


def _purge(app: Any, env: Any, docname: str) -> None:
    tables = _tables(env)
    for key in [k for k, (doc, _) in tables.items() if doc == docname]:
        del tables[key]


def _merge(app: Any, env: Any, docnames: Any, other: Any) -> None:
    for key, where in _tables(other).items():
        _tables(env).setdefault(key, where)


def _link_types(app: Any, doctree: nodes.document, docname: str) -> None:
    """Each type naming a part a table describes becomes a link to it; others plain text."""
    from sphinx.util.nodes import make_refnode

    tables = _tables(app.env)
    for node in list(doctree.findall(json_type_ref)):
        text = node.astext()
        where = tables.get(node["part"])
        if where is None:
            node.replace_self(nodes.Text(text))
        else:
            node.replace_self(make_refnode(app.builder, docname, where[0], where[1],
                                           nodes.Text(text), text))


def setup(app: Any) -> dict[str, Any]:
    """Register the directive with Sphinx."""
    app.add_node(json_type_ref)
    app.add_directive("navlab-json-schema", JsonSchemaTable)
    app.connect("env-purge-doc", _purge)
    app.connect("env-merge-info", _merge)
    app.connect("doctree-resolved", _link_types)
    return {"parallel_read_safe": True, "parallel_write_safe": True}


if __name__ == "__main__":  # python docs/_ext/navlab_json_schema.py TARGET... [--name NAME]
    import sys

    args = sys.argv[1:]
    label = "json-" + split_target(args[0])[0]
    if "--name" in args:
        i = args.index("--name")
        label = args[i + 1]
        del args[i:i + 2]
    print(list_table(args, label), end="")
