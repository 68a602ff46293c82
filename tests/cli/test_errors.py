"""Errors a person can act on (issue 25, item 5).

Each bad input is one line on stderr, exit 2, before any work is done: a mistyped
name suggests the closest valid ones, a coordinate written wrong spells out the
format, an output path that cannot be written is refused up front (and a write that
fails later is one line too), each note is printed once, and every command's help
fits a screen and ends with examples.
"""

from __future__ import annotations

import errno
import os
import re
import sys
from pathlib import Path

import pytest

from navlab.cli.app import app
from navlab.core.errors import InvalidOption, UnknownAlgorithm
from navlab.io.builtin import data_path
from tests.cli.test_cli import run

STUDY = "builtin:study-2"  # 10x10, the comparison study's second scenario
Q = ("-s", "0,7", "-g", "9,1")  # a query on it that has a path
ROOM = "builtin:arena"  # the robot room: 0.05 m per cell


def error_line(code: int, out: str, err: str) -> str:
    """The one line of a bad-input error (exit 2, nothing on stdout, no traceback)."""
    assert code == 2, (code, out, err)
    assert "Traceback" not in err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert out == "", out
    return lines[0]


def bad(capsys, *args) -> str:
    return error_line(*run(capsys, *args))


# ------------------------------------------------------------------ did you mean
@pytest.mark.parametrize("args, listed, hint", [
    (["plan", STUDY, *Q, "-a", "astr"], "unknown algorithm 'astr'; choose one of",
     "did you mean 'astar'?"),
    (["plan", STUDY, *Q, "-a", "dijsktra"], "unknown algorithm", "did you mean 'dijkstra'?"),
    (["plan", STUDY, *Q, "-a", "dstarlite"], "unknown algorithm", "'dstar-lite'"),
    (["plan", STUDY, *Q, "-a", "A_Star"], "unknown algorithm", "did you mean 'astar'?"),
    (["plan", STUDY, *Q, "--heuristic", "euclidian"], "unknown heuristic 'euclidian'",
     "did you mean 'euclidean'?"),
    (["plan", ROOM, "-s", "2,6", "-g", "36,40", "--objective", "safst"],
     "'safst' is not one of", "did you mean 'safest'?"),
    (["plan", STUDY, *Q, "--view", "ful"], "is not one of", "did you mean 'full'?"),
    (["plan", STUDY, *Q, "--tie-break", "lifi"], "is not one of", "did you mean 'lifo'?"),
    (["plan", STUDY, *Q, "--unknown", "fre"], "is not one of", "did you mean 'free'?"),
    (["plan", "builtin:arna", *Q], "unknown built-in map 'arna'", "did you mean 'arena'?"),
    (["compare", STUDY, *Q, "--algorithms", "astar,dijstra"], "unknown algorithm 'dijstra'",
     "did you mean 'dijkstra'?"),
    (["compare", STUDY, *Q, "--heuristic", "octil"], "unknown heuristic",
     "did you mean 'octile'?"),
    (["explain", STUDY, *Q, "-a", "dijkstr"], "is not one of", "did you mean 'dijkstra'?"),
    (["explain", STUDY, *Q, "--heuristic", "manhatan"], "unknown heuristic",
     "did you mean 'manhattan'?"),
    (["replan", STUDY, *Q, "-c", "x.json", "-a", "lpa-star"], "is not one of",
     "did you mean 'lpastar'?"),
    (["simulate", "utrap"], "no such scenario file or built-in scenario",
     "did you mean 'u-trap'?"),
    (["simulate", "corridor-box", "--controller", "dwaa"], "unknown controller 'dwaa'",
     "did you mean 'dwa'?"),
    (["simulate", "corridor-box", "--planner", "astr"], "unknown algorithm",
     "did you mean 'astar'?"),
    (["simulate", "corridor-box", "--replanner", "dstarlite"], "--replanner must be one of",
     "did you mean 'dstar-lite'?"),
    (["simulate", "corridor-box", "--compare", "dwa,vhf"], "unknown controller 'vhf'",
     "did you mean 'vfh'?"),
    (["simulate", "corridor-box", "--view", "paht"], "is not one of",
     "did you mean 'path'?"),
    (["bench", data_path("arena.map.scen"), "-a", "astar,jsp"], "unknown algorithm 'jsp'",
     "did you mean 'jps'?"),
    (["plan", STUDY, *Q, "-a", "prm", "-o", "conection=knn"],
     "unknown option(s) conection; prm takes check_step, connect_radius, connection",
     "did you mean 'connection'?"),
    (["simulate", "corridor-box", "--param", "horizn=2"],
     "controller.params.horizn: dwa has no such parameter", "did you mean 'horizon'?"),
])
def test_a_mistyped_name_suggests_the_closest(capsys, args, listed, hint):
    line = bad(capsys, *args)
    assert listed in line and hint in line, line
    assert line.endswith("?") or "(see 'navlab" in line, line


@pytest.mark.parametrize("body, hint", [
    ("robot: {radious: 0.2}\n", ":4: robot.radious: unknown key; expected one of kind, radius"),
    ("planer: {name: astar}\n", "did you mean 'planner'?"),
    ("planner: {objective: safe}\n", "did you mean 'safest'?"),
    ("planner: {replanner: lpa}\n", "did you mean 'lpastar'?"),
    ("controller: {name: pure_pursuit}\n", "did you mean 'pure-pursuit'?"),
])
def test_a_mistyped_name_in_a_scenario_file_suggests_too(capsys, tmp_path, body, hint):
    f = tmp_path / "s.yaml"
    f.write_text("map: {room: [4, 2]}\nstart: [1, 1]\ngoal: [3, 1]\n" + body)
    line = bad(capsys, "simulate", f)
    assert hint in line and line.endswith("?"), line


def test_report_still_names_a_missing_database(capsys, tmp_path):
    line = bad(capsys, "report", tmp_path / "none.sqlite")
    assert "none.sqlite" in line and "--out" not in line, line


def test_a_name_far_from_every_valid_one_lists_them_without_a_guess(capsys):
    line = bad(capsys, "plan", STUDY, *Q, "-a", "zzzzzz")
    assert "choose one of bfs, dfs" in line and "did you mean" not in line


def test_the_python_api_suggests_too(tmp_path):
    from navlab.local import registry as controllers
    from navlab.planners import registry
    from navlab.planners.graph.heuristics import heuristic_code
    from navlab.planners.objectives import OBJECTIVES
    from navlab.sim.scenario import load_scenario, parse_scenario

    with pytest.raises(UnknownAlgorithm, match=r"choose one of .*; did you mean 'astar'\?$"):
        registry.get("astr")
    with pytest.raises(InvalidOption, match=r"did you mean 'pure-pursuit'\?$"):
        controllers.get("pure_pursuit")
    with pytest.raises(InvalidOption, match=r"did you mean 'euclidean'\?$"):
        heuristic_code("Euclidian")
    with pytest.raises(InvalidOption, match=r"did you mean 'u-trap'\?$"):
        load_scenario("utrap")
    with pytest.raises(Exception, match=r"planner.replanner: .*did you mean 'dstar-lite'\?$"):
        parse_scenario("map: {room: [4, 2]}\nstart: [1, 1]\ngoal: [3, 1]\n"
                       "planner: {replanner: dstar_lite}\n")
    from navlab.planners.objectives import _check_objective

    assert OBJECTIVES == ("shortest", "balanced", "safest")
    with pytest.raises(InvalidOption, match=r"unknown objective 'safe'; choose one of "
                       r"shortest, balanced, safest; did you mean 'safest'\?$"):
        _check_objective("safe")


# ------------------------------------------------------------------- coordinates
@pytest.mark.parametrize("args, fragments", [
    (["plan", STUDY, "--start", "0", "7", "-g", "9,1"],
     ["--start: expected X,Y (two integers) as one word, got '0' and then '7'",
      "write --start 0,7"]),
    (["plan", STUDY, "-s", "0,", "7", "-g", "9,1"], ["write --start 0,7"]),
    (["plan", STUDY, "-s", "0,7", "--goal=9", "1"], ["write --goal 9,1"]),
    (["plan", STUDY, "-s", "0;7", "-g", "9,1"],
     ["--start: expected X,Y (two integers), got '0;7'", "write --start 0,7"]),
    (["plan", STUDY, "-s", "a,b", "-g", "9,1"],
     ["--start: expected X,Y (two integers), got 'a,b'", "e.g. --start 3,4"]),
    (["plan", STUDY, "-s", "3", "-g", "9,1"],
     ["got '3'", "write X,Y with a comma and no space, e.g. --start 3,4"]),
    (["plan", STUDY, "-s", "0,7", "-g", "1.5,2"],
     ["--goal: expected X,Y (two integers), got '1.5,2'", "cells are whole numbers",
      "for metres add --world"]),
    (["plan", ROOM, "--world", "-s", "0.25", "0.25", "-g", "2.75,2.75"],
     ["--start: expected X,Y in metres (two numbers) as one word",
      "write --start 0.25,0.25"]),
    (["plan", ROOM, "--world", "-s", "a,b", "-g", "2.75,2.75"],
     ["--start: expected X,Y in metres (two numbers), got 'a,b'", "e.g. --start 0.5,1.25"]),
    (["plan", ROOM, "--world", "-s", "0.25;0.25", "-g", "2.75,2.75"],
     ["write --start 0.25,0.25"]),
    (["compare", STUDY, "-s", "0", "7", "-g", "9,1"], ["write --start 0,7"]),
    (["explain", STUDY, "-s", "0,7", "-g", "9", "1"], ["write --goal 9,1"]),
    (["policy", STUDY, "--goal", "9", "1"], ["write --goal 9,1"]),
    (["replan", STUDY, "-s", "0", "-7", "-g", "9,1", "-c", "x.json"],
     ["write --start 0,-7"]),
])
def test_a_coordinate_written_wrong_spells_out_the_format(capsys, args, fragments):
    line = bad(capsys, *args)
    for f in fragments:
        assert f in line, line


# ------------------------------------------------------------------ output paths
def _outputs(tmp_path: Path, bad_path: Path) -> list[tuple[str, list[str]]]:
    """Every output flag of every command, with ``bad_path`` (its suffix adjusted)."""

    def p(suffix: str) -> str:
        return str(bad_path.with_suffix(suffix)) if suffix else str(bad_path.with_suffix(""))

    changes = tmp_path / "changes.json"
    return [
        ("--plot", ["plan", STUDY, *Q, "--plot", p(".png")]),
        ("--plot", ["plan", ROOM, "-s", "2,6", "-g", "36,40", "--radius", "0.1",
                    "--plot", p(".png")]),
        ("--export", ["plan", ROOM, "-s", "2,6", "-g", "36,40", "--export", p(".csv")]),
        ("--plot", ["compare", STUDY, *Q, "--plot", p(".png")]),
        ("--out", ["demo", "--out", p("")]),
        ("--db", ["bench", data_path("arena.map.scen"), "--db", p(".sqlite")]),
        ("--out", ["report", tmp_path / "r.sqlite", "--out", p("")]),
        ("--plot", ["simulate", "corridor-box", "--plot", p(".png")]),
        ("--gif", ["simulate", "corridor-box", "--gif", p(".gif")]),
        ("--trajectory", ["simulate", "corridor-box", "--trajectory", p(".csv")]),
        ("--plot", ["simulate", "corridor-box", "--compare", "dwa,vfh", "--plot", p(".png")]),
        ("--gif", ["replan", STUDY, *Q, "-c", changes, "--gif", p(".gif")]),
        ("--plot", ["policy", STUDY, "--goal", "9,1", "--plot", p(".png")]),
        ("--values", ["policy", STUDY, "--goal", "9,1", "--values", p(".npy")]),
        ("--gif", ["explain", STUDY, *Q, "--gif", p(".gif")]),
        ("--out", ["explain", STUDY, *Q, "--out", p("")]),
    ]


def _tree(root: Path) -> set[str]:
    return {str(q.relative_to(root)) for q in root.rglob("*")}


@pytest.mark.parametrize("k", range(16))
@pytest.mark.parametrize("where", ["under-a-file", "deep-under-a-file", "proc"])
def test_an_output_that_cannot_be_written_is_refused_before_any_work(capsys, tmp_path, k,
                                                                    where):
    (tmp_path / "file.txt").write_text("not a folder")
    (tmp_path / "changes.json").write_text('[{"position": [0, 7], "blocked": [[5, 5]]}]')
    if where == "proc":
        if not Path("/proc/self").is_dir():
            pytest.skip("no /proc here")
        bad_path = Path("/proc/navlab-no-such/sub/x")  # even root cannot create it
    else:
        bad_path = tmp_path / "file.txt" / ("x" if where == "under-a-file" else "a/b/x")
    flag, args = _outputs(tmp_path, bad_path)[k]
    before = _tree(tmp_path)
    line = bad(capsys, *args)
    value = str(args[args.index(flag) + 1])
    assert line.startswith(f"navlab: error: {flag} {value}"), line
    assert "cannot" in line, line
    assert _tree(tmp_path) == before  # nothing created
    assert not Path("/proc/navlab-no-such").exists()


@pytest.mark.skipif(sys.platform == "win32" or os.geteuid() == 0,
                    reason="root writes into read-only folders")
def test_a_read_only_folder_is_refused(capsys, tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        line = bad(capsys, "plan", STUDY, *Q, "--plot", ro / "new" / "x.png")
        assert "--plot" in line and "cannot create the folder" in line
        line = bad(capsys, "plan", STUDY, *Q, "--plot", ro / "x.png")
        assert "cannot write into the folder" in line
        assert list(ro.iterdir()) == []
    finally:
        ro.chmod(0o700)


def test_a_folder_the_user_may_not_write_is_refused(capsys, tmp_path, monkeypatch):
    """What a read-only folder does to a user who is not root, simulated for root."""
    import tempfile

    def denied(*args, **kwargs):
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES))

    monkeypatch.setattr(tempfile, "mkstemp", denied)
    line = bad(capsys, "plan", STUDY, *Q, "--plot", tmp_path / "x.png")
    assert line == (f"navlab: error: --plot {tmp_path / 'x.png'}: cannot write into the folder "
                    f"{tmp_path}: {os.strerror(errno.EACCES)}")
    line = bad(capsys, "simulate", "corridor-box", "--trajectory", tmp_path / "a" / "t.csv")
    assert "cannot write into the folder" in line
    assert list(tmp_path.iterdir()) == []  # a/ was made to try, and removed
    monkeypatch.setattr(Path, "mkdir", denied)
    line = bad(capsys, "explain", STUDY, *Q, "--out", tmp_path / "a" / "b")
    assert line == (f"navlab: error: --out {tmp_path / 'a' / 'b'}: cannot create the folder "
                    f"{tmp_path / 'a'}: {os.strerror(errno.EACCES)}")


def test_an_existing_folder_is_not_a_file_name(capsys, tmp_path):
    (tmp_path / "pic.png").mkdir()
    line = bad(capsys, "plan", STUDY, *Q, "--plot", tmp_path / "pic.png")
    assert line == f"navlab: error: --plot {tmp_path / 'pic.png'}: is a folder; give a file name"
    (tmp_path / "f.txt").write_text("x")
    line = bad(capsys, "explain", STUDY, *Q, "--out", tmp_path / "f.txt")
    assert f"--out {tmp_path / 'f.txt'}: exists and is not a folder" in line


def test_folders_are_created_only_when_the_command_writes(capsys, tmp_path):
    # bad input found after the output check: the folder the check tried is gone
    line = bad(capsys, "plan", STUDY, "-s", "99,99", "-g", "9,1", "--plot",
               tmp_path / "new" / "deep" / "x.png")
    assert "start 99,99 is outside" in line
    assert list(tmp_path.iterdir()) == []
    # a run that writes creates them
    code, _out, err = run(capsys, "plan", STUDY, *Q, "--plot", tmp_path / "new" / "deep" / "x.png")
    assert code == 0, err
    assert (tmp_path / "new" / "deep" / "x.png").stat().st_size > 1000


def _disk_full(*args, **kwargs):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def test_a_write_that_fails_later_is_one_line_too(capsys, tmp_path, monkeypatch):
    import matplotlib.figure

    import navlab.io._common

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", _disk_full)
    png = tmp_path / "x.png"
    line = bad(capsys, "plan", STUDY, *Q, "--plot", png)
    assert line == f"navlab: error: --plot {png}: cannot write: {os.strerror(errno.ENOSPC)}"
    assert list(tmp_path.iterdir()) == []  # no half-written file, no temporary one

    monkeypatch.setattr(navlab.io._common, "_write_temp", _disk_full)
    npy = tmp_path / "v.npy"
    line = bad(capsys, "policy", STUDY, "--goal", "9,1", "--values", npy)
    assert line.startswith(f"navlab: error: --values {npy}: cannot write: ")
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------------ notes
def test_each_note_is_printed_once(capsys):
    # every waypoint planner notes that the move model does not apply: once, not 10 times
    # (four waypoint planners and A*: every grid planner would compile its 4-connected
    # kernels, a minute on a cold cache, for a check of the notes)
    code, out, err = run(capsys, "compare", STUDY, *Q, "--connectivity", "4", "--algorithms",
                         "astar,theta-star,lazy-theta-star,prm,rrt")
    assert code == 0, err
    notes = [ln for ln in out.splitlines() if ln.startswith("note")]
    texts = [ln.split("): ", 1)[1] for ln in notes]
    assert len(texts) == len(set(texts)), notes
    (moves,) = [ln for ln in notes if "the move model (4-connected) does not apply" in ln]
    assert moves.startswith("note (theta-star, lazy-theta-star, prm, rrt): "), moves
    assert ": plans straight segments" in moves


def test_grouped_notes_and_events():
    from navlab.cli._options import grouped_events, grouped_notes

    assert grouped_notes([("a", "a x"), ("b", "b x"), ("a", "y"), ("a", "a x")]) == [
        (["a", "b"], "x"), (["a"], "y")]
    evs = [{"t": float(t), "kind": "no path", "note": "boxed in"} for t in range(9)]
    evs.insert(3, {"t": 2.5, "kind": "collision", "note": "wall"})
    assert grouped_events(evs, ["no path", "collision"]) == [
        "t=0.0 s no path: boxed in (9 times, the last at t=8.0 s)",
        "t=2.5 s collision: wall",
    ]


def test_plan_prints_a_note_once(capsys):
    code, out, err = run(capsys, "plan", STUDY, *Q, "-a", "rrt", "--connectivity", "4",
                         "-o", "k=5")
    assert code == 0, err
    notes = [ln for ln in out.splitlines() if "note:" in ln]
    assert notes and len(notes) == len(set(notes)), out


def test_the_reason_of_no_path_is_printed_once(capsys):
    code, out, err = run(capsys, "plan", ROOM, "--world", "-s", "0.25,0.25", "-g", "2.75,2.75",
                         "--radius", "0.3")
    assert code == 1
    assert (out + err).count("is inside an inflated obstacle") == 1, (out, err)
    assert err.startswith("navlab: no path: the start 5,56")


# ------------------------------------------------------------------------- help
COMMANDS = sorted(app.commands)


@pytest.mark.parametrize("name", [None, *COMMANDS])
def test_help_fits_a_screen_and_ends_with_examples(capsys, monkeypatch, name):
    monkeypatch.setenv("COLUMNS", "100")
    code, out, _ = run(capsys, *([name] if name else []), "--help")
    assert code == 0
    lines = out.rstrip("\n").splitlines()
    assert len(lines) <= 44, f"{name}: {len(lines)} lines\n{out}"     # a 100 x 48 terminal
    assert max(len(ln) for ln in lines) <= 100, out
    assert "Examples" in out, out
    tail = out[out.rindex("Examples"):]
    assert tail.count("navlab ") >= 2, tail
    assert "src/navlab" not in out and ".py" not in out, out


def test_help_examples_use_only_what_ships():
    """The examples name built-in maps and scenarios, not files of a source tree."""
    from navlab.sim.scenario import builtin_names

    for name, cmd in app.commands.items():
        text = cmd.epilog or cmd.help or ""
        for m in re.findall(r"builtin:([\w-]+)", text):
            assert m in ("arena", "study-1", "study-2"), (name, m)
        for m in re.findall(r"navlab simulate ([a-z][\w-]*)", text):
            assert m in builtin_names(), (name, m)
