"""Scenario files to queries: lookup of maps, filters, checks, run identity, batches."""

from __future__ import annotations

import pytest

from navlab import MapFormatError
from navlab.bench.suites import (
    load_suite,
    make_batches,
    parse_algorithms,
    parse_buckets,
    run_identity,
)
from navlab.core.errors import InvalidOption
from navlab.io import read_scenarios, write_scenarios

from .conftest import make_suite


def test_buckets_and_algorithms_parse():
    assert parse_buckets(None) is None and parse_buckets(" ") is None
    assert parse_buckets("1, 4-6,4") == {1, 4, 5, 6}
    for bad in ("x", "3-1", "-2", "1-2-3"):
        with pytest.raises(InvalidOption, match="--buckets"):
            parse_buckets(bad)
    assert parse_algorithms("astar,bfs,astar") == ("astar", "bfs")
    with pytest.raises(InvalidOption):
        parse_algorithms(",")


def test_map_found_by_the_rows_map_column_and_in_map_dir(tmp_path):
    scen = make_suite(tmp_path, name="grid-a", lines=5)
    suite = load_suite([scen])
    assert len(suite) == 5 and len(suite.maps) == 1
    (entry,) = suite.maps.values()
    assert entry.path == (tmp_path / "grid-a.map").resolve()
    # the scenario elsewhere, the maps in --map-dir
    other = tmp_path / "scens"
    other.mkdir()
    moved = other / scen.name
    moved.write_bytes(scen.read_bytes())
    with pytest.raises(MapFormatError, match=r"grid-a-random-1\.scen:2: map 'grid-a.map' not found"):
        load_suite([moved])
    assert len(load_suite([moved], map_dir=tmp_path)) == 5
    with pytest.raises(MapFormatError, match="not found in --map-dir"):
        load_suite([moved], map_dir=other)


def test_filters_limit_sample_buckets(tmp_path):
    scen = make_suite(tmp_path, lines=40)
    rows = read_scenarios(scen)
    assert [ln.scenario.line for ln in load_suite([scen], limit=7).lines] == list(range(2, 9))
    s1 = [ln.scenario.line for ln in load_suite([scen], sample=10, seed=3).lines]
    s2 = [ln.scenario.line for ln in load_suite([scen], sample=10, seed=3).lines]
    s3 = [ln.scenario.line for ln in load_suite([scen], sample=10, seed=4).lines]
    assert s1 == s2 == sorted(s1) and len(s1) == 10 and s1 != s3
    b = rows[0].bucket
    picked = load_suite([scen], buckets=frozenset({b})).lines
    assert picked and all(ln.scenario.bucket == b for ln in picked)
    assert len(picked) == sum(r.bucket == b for r in rows)
    with pytest.raises(InvalidOption, match="not both"):
        load_suite([scen], limit=2, sample=2)
    with pytest.raises(InvalidOption, match="--limit must be a positive"):
        load_suite([scen], limit=0)


def test_the_same_file_twice_counts_once(tmp_path):
    scen = make_suite(tmp_path, lines=4)
    assert len(load_suite([scen, tmp_path / "." / scen.name])) == 4


@pytest.mark.parametrize("edit, message", [
    (lambda s: s.__class__(s.bucket, s.map, s.width + 1, s.height, s.start, s.goal, s.optimal),
     r":3: the line says the map is 33x24, but .* is 32x24"),
    (lambda s: s.__class__(s.bucket, "nowhere.map", s.width, s.height, s.start, s.goal, s.optimal),
     r":3: map 'nowhere.map' not found"),
])
def test_bad_lines_name_file_and_line(tmp_path, edit, message):
    scen = make_suite(tmp_path, lines=3)
    rows = read_scenarios(scen)
    rows[1] = edit(rows[1])
    write_scenarios(scen, rows)
    with pytest.raises(MapFormatError, match=message):
        load_suite([scen])


def test_blocked_start_is_an_error_naming_the_line(tmp_path):
    scen = make_suite(tmp_path, lines=3, density=0.3)
    suite = load_suite([scen])
    occ = next(iter(suite.maps.values())).grid.occupancy
    y, x = map(int, divmod(int(occ.argmax()), occ.shape[1]))
    rows = read_scenarios(scen)
    s = rows[2]
    rows[2] = s.__class__(s.bucket, s.map, s.width, s.height, (x, y), s.goal, s.optimal)
    write_scenarios(scen, rows)
    with pytest.raises(MapFormatError, match=rf":4: start {x},{y} is on an obstacle of rnd.map"):
        load_suite([scen])


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(MapFormatError, match="no such file"):
        load_suite([tmp_path / "none.scen"])
    bad = tmp_path / "bad.scen"
    bad.write_text("version 1\n0\tx.map\t4\n")
    with pytest.raises(MapFormatError, match=r"bad.scen:2: expected 9"):
        load_suite([bad])


def test_run_identity_depends_on_content_not_on_execution(tmp_path):
    scen = make_suite(tmp_path, lines=6)
    suite = load_suite([scen])
    rid, params = run_identity(suite, ["astar", "bfs"])
    assert run_identity(load_suite([scen]), ["bfs", "astar"])[0] == rid
    assert run_identity(suite, ["astar"])[0] != rid
    assert run_identity(suite, ["astar", "bfs"], time_limit=1.0)[0] != rid
    assert run_identity(load_suite([scen], limit=3), ["astar", "bfs"])[0] != rid
    assert params["moves"].startswith("8-connected")
    rows = read_scenarios(scen)
    write_scenarios(scen, rows[:-1])  # the file changed: a new run
    assert run_identity(load_suite([scen]), ["astar", "bfs"])[0] != rid


def test_batches_split_per_map_and_skip_done(tmp_path):
    a = make_suite(tmp_path, name="a", lines=10, seed=1)
    b = make_suite(tmp_path, name="b", lines=5, seed=2)
    suite = load_suite([a, b])
    batches = make_batches(suite, ["astar", "bfs"], chunk=4)
    assert [len(x.items) for x in batches] == [4, 4, 2, 4, 1]
    assert len({x.batch_id for x in batches}) == len(batches)
    assert all(len({ln.map_key for ln in suite.lines if ln.scen == x.scen}) == 1 for x in batches)
    assert sum(x.size for x in batches) == 30
    first = suite.lines[0]
    done = {(first.scen, first.scenario.line, "astar")}
    again = make_batches(suite, ["astar", "bfs"], done=done, chunk=4)
    assert sum(x.size for x in again) == 29
    assert again[0].items[0] == (first.scenario, ("bfs",))
