"""JSON documented is JSON produced: every ``--json`` output against its schema (issue 25).

The schemas ship in ``navlab/schemas`` (draft 2020-12, one file per command, shared
parts by relative ``$ref``) and docs/json.rst renders its tables from them. Here every
command runs with ``--json`` on small built-in maps, every planner through ``plan``,
with and without a path, and each output is validated with the registry of all the
shipped schemas: a field that no schema describes, a field the schema says is always
printed and is not, a wrong type or an infinity (the commands print ``null``) fails.
"""

from __future__ import annotations

import json
from functools import cache
from typing import Any

import pytest
from jsonschema import Draft202012Validator
from referencing import Registry, Resource

from navlab import schemas
from navlab.bench.warmup import FAMILIES
from navlab.cli.app import app, main
from navlab.io.builtin import data_path
from navlab.local import registry as controllers
from navlab.planners import registry as planners

ARENA = data_path("arena.map")  # MovingAI's 49 x 49 (no resolution)
STUDY = "builtin:study-2"  # 10 x 10
ROOM = "builtin:arena"  # 3 m x 3 m at 0.05 m (a resolution: metres)
Q = ("-s", "0,7", "-g", "9,1")
WORLD = ("--world", "-s", "0.25,0.25", "-g", "2.75,2.75", "--radius", "0.15")
DRAFT = "https://json-schema.org/draft/2020-12/schema"

#: parts of a schema that close nothing themselves: the objects that take them in
#: through allOf / if-then close them (unevaluatedProperties: false)
PARTS = {("plan", "/$defs/search"), ("plan", "/$defs/continuous"), ("plan", "/$defs/robot")}


@cache
def registry() -> Registry:
    return Registry().with_resources(
        (schemas.file_name(n), Resource.from_contents(schemas.schema(n)))
        for n in schemas.names())


@cache
def validator(name: str) -> Draft202012Validator:
    return Draft202012Validator(schemas.schema(name), registry=registry())


def check(name: str, doc: Any) -> Any:
    """Validate ``doc`` against schema ``name``, every error in the message."""
    errors = sorted(validator(name).iter_errors(doc), key=lambda e: list(e.absolute_path))
    assert not errors, f"{name}: " + "\n".join(
        f"at {'/'.join(map(str, e.absolute_path)) or '(top)'}: {e.message[:300]}"
        for e in errors[:10])
    return doc


def _no_infinity(text: str) -> float:
    raise AssertionError(f"{text} in the JSON output (infinities are printed as null)")


def output(capsys, *args: Any, codes: tuple[int, ...] = (0,)) -> Any:
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    assert code in codes, f"exit {code}: {err}"
    return json.loads(out, parse_constant=_no_infinity)


def walk(node: Any, pointer: str = ""):
    """Every dict in a schema with its JSON pointer."""
    if isinstance(node, dict):
        yield pointer, node
        for k, v in node.items():
            yield from walk(v, f"{pointer}/{k}")
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from walk(v, f"{pointer}/{i}")


# ------------------------------------------------------------------ the schemas
def test_there_is_a_schema_for_every_command_with_json():
    with_json = {name for name, cmd in app.commands.items()
                 if any(p.name == "json_out" for p in cmd.params)}
    assert with_json == {"plan", "compare", "planners", "examples", "bench", "replan",
                         "policy", "simulate", "warmup", "explain"}
    assert set(schemas.names()) == with_json | {"common", "simulate-compare"}


@pytest.mark.parametrize("name", schemas.names())
def test_every_schema_is_valid_and_its_refs_resolve(name):
    s = schemas.schema(name)
    assert s["$schema"] == DRAFT and s.get("title") and s.get("description")
    Draft202012Validator.check_schema(s)
    resolver = registry().resolver(base_uri=schemas.file_name(name))
    for where, node in walk(s):
        if "$ref" in node:
            assert resolver.lookup(node["$ref"]).contents, f"{name}{where}: {node['$ref']}"


@pytest.mark.parametrize("name", schemas.names())
def test_every_property_has_a_description_and_a_type(name):
    s = schemas.schema(name)
    for where, node in walk(s):
        props = node.get("properties") if not where.endswith("/properties") else None
        for key, prop in (props or {}).items():
            at = f"{name}{where}/properties/{key}"
            assert str(prop.get("description", "")).strip(), f"{at}: no description"
            assert {"type", "$ref", "anyOf", "oneOf"} & set(prop), f"{at}: no type"
        # a closed set of words: the description names each (`value`)
        values = node.get("enum", [])
        if "description" in node and all(isinstance(v, str) for v in values):
            for v in values:
                assert f"`{v}`" in node["description"], f"{name}{where}: `{v}` not described"


@pytest.mark.parametrize("name", schemas.names())
def test_every_object_is_closed_so_an_undocumented_field_fails(name):
    for where, node in walk(schemas.schema(name)):
        if "properties" not in node or where.endswith("/properties") or (name, where) in PARTS:
            continue
        closed = node.get("additionalProperties") is False or node.get(
            "unevaluatedProperties") is False
        assert closed, f"{name}{where}: neither additionalProperties nor " \
                       "unevaluatedProperties is false"


def test_an_undocumented_or_missing_field_fails():
    doc = {"file": "m.map", "name": "m", "width": 3, "height": 2}
    v = Draft202012Validator(schemas.schema("common")["$defs"]["map"])
    assert v.is_valid(doc)
    assert not v.is_valid({**doc, "extra": 1}) and not v.is_valid({"file": "m.map"})


# ------------------------------------------------------------------ plan
@pytest.mark.parametrize("algorithm", planners.names())
def test_plan_json_of_every_planner(capsys, algorithm):
    budget = ("--iterations", "400") if planners.get(algorithm).seeded else ()
    d = check("plan", output(capsys, "plan", STUDY, *Q, "-a", algorithm, *budget, "--json",
                             codes=(0, 1, 3)))
    assert d["algorithm"] == algorithm
    assert d["found"] == (d["status"] == "found")
    assert d["steps"] == max(len(d["path"]) - 1, 0)  # the path's moves, every family


def test_plan_json_steps_are_the_moves_of_the_path_for_the_potential_field(capsys):
    d = check("plan", output(capsys, "plan", STUDY, *Q, "-a", "potential-field", "--json",
                             codes=(1,)))
    assert d["status"] == "local_minimum" and d["stall_at"] is not None
    assert d["steps"] == max(len(d["path"]) - 1, 0) and d["descent_steps"] > 0


def test_plan_json_without_a_path_and_at_a_budget(capsys, tmp_path):
    walled = tmp_path / "walled.map"
    walled.write_text("type octile\nheight 3\nwidth 5\nmap\n..@..\n..@..\n..@..\n")
    d = check("plan", output(capsys, "plan", walled, "-s", "0,0", "-g", "4,0", "--json",
                             codes=(1,)))
    assert d["status"] == "no_path" and d["cost"] is None and d["path"] == []
    d = check("plan", output(capsys, "plan", walled, "-s", "0,0", "-g", "4,0", "--edge-wall",
                             "--json", codes=(1,)))
    assert d["reason"] and d["metrics"] is None and d["start_xy"] is None
    d = check("plan", output(capsys, "plan", ARENA, "-s", "1,10", "-g", "40,40",
                             "--max-expansions", "5", "--json", codes=(3,)))
    assert d["status"] == "expansion_limit"


@pytest.mark.parametrize("extra", [
    ("--simplify",),
    ("--objective", "safest", "--rdp", "0.05", "--smooth", "--min-spacing", "0.1"),
    ("--objective", "balanced", "-a", "theta-star"),
    ("-a", "rrt", "--iterations", "300"),
], ids=["simplify", "safest-postprocessed", "balanced-theta", "rrt"])
def test_plan_json_with_robot_options(capsys, tmp_path, extra):
    export = tmp_path / "waypoints.csv"
    d = check("plan", output(capsys, "plan", ROOM, *WORLD, *extra, "--export", export,
                             "--json"))
    assert d["export"] == str(export) and d["waypoints_xy"]
    assert ("postprocess" in d) == any(a in extra for a in ("--simplify", "--smooth"))


def test_plan_json_robot_without_a_resolution_or_a_fit(capsys):
    d = check("plan", output(capsys, "plan", ARENA, "-s", "1,10", "-g", "40,40", "--edge-wall",
                             "--json"))
    assert d["found"] and d["path_xy"] == [] and d["waypoints_xy"] is None
    d = check("plan", output(capsys, "plan", ROOM, "--world", "-s", "0.05,0.05", "-g",
                             "2.75,2.75", "--radius", "0.3", "--json", codes=(1,)))
    assert d["reason"] and d["waypoints_xy"] == []


# ------------------------------------------------------------------ compare, lists
def test_compare_json(capsys):
    d = check("compare", output(capsys, "compare", STUDY, *Q, "--iterations", "300", "--json"))
    assert {r["algorithm"] for r in d["results"]} == set(planners.names())
    d = check("compare", output(capsys, "compare", ARENA, "-s", "1,10", "-g", "40,40",
                                "--corner-cutting", "--algorithms", "astar,theta-star,prm",
                                "--json"))
    assert d["left_out"] == []
    d = check("compare", output(capsys, "compare", STUDY, *Q, "--corner-cutting",
                                "--iterations", "300", "--json"))
    assert [x["algorithm"] for x in d["left_out"]] == ["jps"]


def test_planners_and_examples_json(capsys):
    rows = check("planners", output(capsys, "planners", "--json"))
    assert [r["name"] for r in rows] == planners.names()
    rows = check("examples", output(capsys, "examples", "--json"))
    assert rows


def test_bench_json_every_line(capsys):
    code = main(["bench", str(data_path("arena.map.scen")), "-a", "astar,bfs,theta-star",
                 "--limit", "3", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    lines = out.splitlines()
    assert len(lines) == 9
    for line in lines:
        check("bench", json.loads(line, parse_constant=_no_infinity))


# ------------------------------------------------------------------ replan, policy, explain
def test_replan_json(capsys, tmp_path):
    ch = tmp_path / "changes.json"
    ch.write_text('[{"position": [1, 10], "blocked": [[8, 10]]}, {"freed": [[8, 10]]}]')
    d = check("replan", output(capsys, "replan", ARENA, "-s", "1,10", "-g", "40,40", "-c", ch,
                               "--json"))
    assert len(d["steps"]) == 2 and "astar_expanded" in d["totals"]
    ch.write_text("[]")
    d = check("replan", output(capsys, "replan", ARENA, "-s", "1,10", "-g", "40,40", "-c", ch,
                               "-a", "lpastar", "--json"))
    assert d["steps"] == [] and "astar_expanded" not in d["totals"]
    open_map = tmp_path / "open.map"
    open_map.write_text("type octile\nheight 3\nwidth 5\nmap\n.....\n.....\n.....\n")
    ch.write_text('[{"blocked": [[3, 0], [3, 1], [3, 2]]}]')
    d = check("replan", output(capsys, "replan", open_map, "-s", "0,0", "-g", "4,0", "-c", ch,
                               "--json", codes=(1,)))
    assert d["steps"][0]["status"] == "no_path"


def test_policy_json(capsys, tmp_path):
    d = check("policy", output(capsys, "policy", STUDY, "-g", "9,1", "--json"))
    assert "start" not in d
    d = check("policy", output(capsys, "policy", STUDY, "-g", "9,1", "-s", "0,7",
                               "--episodes", "20", "--json"))
    assert len(d["monte_carlo"]["strategies"]) == 3
    d = check("policy", output(capsys, "policy", STUDY, "-g", "9,1", "-s", "0,7",
                               "--max-iterations", "1", "--json", codes=(3,)))
    assert d["converged"] is False
    walled = tmp_path / "walled.map"
    walled.write_text("type octile\nheight 3\nwidth 5\nmap\n..@..\n..@..\n..@..\n")
    d = check("policy", output(capsys, "policy", walled, "-g", "4,0", "-s", "0,0",
                               "--episodes", "5", "--json", codes=(1,)))
    assert d["expected_cost"] is None and d["path"] == [] and "monte_carlo" not in d


def test_explain_json(capsys, tmp_path):
    d = check("explain", output(capsys, "explain", STUDY, *Q, "--json"))
    assert d["complete"] and d["steps"][-1]["goal_reached"]
    d = check("explain", output(capsys, "explain", STUDY, *Q, "-a", "dfs", "--steps", "3",
                                "--json"))
    assert not d["complete"] and any(s["updated"] for s in d["steps"])
    walled = tmp_path / "walled.map"
    walled.write_text("type octile\nheight 3\nwidth 5\nmap\n..@..\n..@..\n..@..\n")
    d = check("explain", output(capsys, "explain", walled, "-s", "0,0", "-g", "4,0", "-a",
                                "jps", "--json", codes=(1,)))
    assert d["path"] is None and d["status"] == "no_path"


# ------------------------------------------------------------------ simulate, warmup
@pytest.mark.parametrize("controller", controllers.names())
def test_simulate_json_of_every_controller(capsys, controller):
    d = check("simulate", output(capsys, "simulate", "corridor-box", "-c", controller,
                                 "--time-limit", "2", "--json", codes=(0, 1)))
    assert d["controller"] == controller


def test_simulate_json_bug_events_replanner_and_trials(capsys):
    d = check("simulate", output(capsys, "simulate", "bug-wall", "-c", "bug1", "--planner",
                                 "none", "--json", codes=(0, 1)))
    assert {"hit", "loop", "leave"} <= {e["kind"] for e in d["events"]}
    assert d["planner"] == d["replanner"] == "none"
    d = check("simulate", output(capsys, "simulate", "corridor-box", "--replanner",
                                 "dstar-lite", "--time-limit", "6", "--json", codes=(0, 1)))
    assert d["replanner"] == "dstar-lite" and "found" in d["events"][0]
    d = check("simulate", output(capsys, "simulate", "corridor-box", "--param",
                                 "objective=global", "--time-limit", "1", "--json",
                                 codes=(0, 1)))
    assert "navigation_function_rebuilds" in d["controller_report"]
    d = check("simulate", output(capsys, "simulate", "corridor-box", "--trials", "2",
                                 "--time-limit", "2", "--json", codes=(0, 1)))
    assert [t["seed"] for t in d["trials"]] == [0, 1] and d["summary"]["trials"] == 2


def test_simulate_compare_json(capsys):
    d = check("simulate-compare", output(capsys, "simulate", "corridor-box", "--compare",
                                         "dwa,bug2", "--trials", "2", "--time-limit", "2",
                                         "--json", codes=(0, 1)))
    assert [c["controller"] for c in d["controllers"]] == ["dwa", "bug2"]
    assert d["seeds"] == [0, 1]


def test_warmup_json(capsys):
    d = check("warmup", output(capsys, "warmup", "--json"))
    assert list(d) == list(FAMILIES) == list(schemas.schema("warmup")["properties"])


def test_no_planner_statistic_shares_a_name_with_a_common_field():
    # PlanResult.to_dict keeps the common fields when a family's stats use the same name
    import numpy as np

    from navlab import GridMap, plan
    from navlab.core.result import PlanResult, PlanStatus

    common = set(PlanResult("x", PlanStatus.NO_PATH, (0, 0), (1, 0)).to_dict())
    grid = GridMap.from_occupancy(np.zeros((6, 8), dtype=bool))
    for name in planners.names():
        r = plan(grid, (0, 0), (7, 5), name, **({"iterations": 200}
                                               if planners.get(name).seeded else {}))
        clash = set(r.stats or {}) & common
        assert not clash, (name, clash)
