"""benchmarks/ab.py, the A/B runner: two revisions of a repository, alternating runs.

Checked on a throwaway repository whose two commits differ in one number that the
measured script prints, so the expected ratio is known exactly.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

AB = Path(__file__).resolve().parents[2] / "benchmarks" / "ab.py"


def load_ab():
    spec = importlib.util.spec_from_file_location("navlab_bench_ab", AB)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def git(repo, *args):
    subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args], cwd=repo,
                   check=True, capture_output=True)


@pytest.fixture
def repo(tmp_path):
    r = tmp_path / "repo"
    (r / "src").mkdir(parents=True)
    git(r, "init", "-q")
    for value in (2.0, 3.0):
        (r / "src" / "speed.py").write_text(f"VALUE = {value}\n")
        git(r, "add", "-A")
        git(r, "commit", "-qm", f"value {value}")
    script = tmp_path / "measure.py"
    script.write_text("import json, speed\nprint('noise line')\n"
                      "print(json.dumps({'t': speed.VALUE, 'u': 2 * speed.VALUE}))\n")
    return r, script


def test_ratio_of_two_revisions_and_worktrees_removed(repo, monkeypatch, capsys):
    r, script = repo
    ab = load_ab()
    monkeypatch.setattr(ab, "ROOT", r)
    assert ab.main(["HEAD~1", "HEAD", "--runs", "3", "--warmup", "0", "--", str(script)]) == 0
    out = capsys.readouterr().out
    row = next(line.split() for line in out.splitlines() if line.startswith("t "))
    assert [float(v) for v in row[1:5]] == [2.0, 3.0, 1.5, 1.5]
    rows = {x["metric"]: x for x in ab.summarise([({"t": 2.0}, {"t": 3.0}),
                                                  ({"t": 4.0}, {"t": 2.0})])}
    assert rows["t"]["pair_min"] == 0.5 and rows["t"]["pair_max"] == 1.5
    listed = subprocess.run(["git", "worktree", "list"], cwd=r, capture_output=True,
                            text=True).stdout.strip().splitlines()
    assert len(listed) == 1  # only the repository itself


def test_working_tree_side_and_bad_input(repo, monkeypatch, capsys):
    r, script = repo
    ab = load_ab()
    monkeypatch.setattr(ab, "ROOT", r)
    (r / "src" / "speed.py").write_text("VALUE = 6.0\n")  # uncommitted
    assert ab.main(["HEAD", ".", "--runs", "1", "--warmup", "0", "--", str(script)]) == 0
    out = capsys.readouterr().out
    assert "+ changes" in out
    assert next(line.split() for line in out.splitlines() if line.startswith("t "))[3] == "2.000"
    assert ab.main(["no-such-rev", ".", "--", str(script)]) == 2
    assert "cannot check out 'no-such-rev'" in capsys.readouterr().err
    bad = script.with_name("bad.py")
    bad.write_text("print('done')\n")
    with pytest.raises(SystemExit, match="not a JSON object of numbers: 'done'"):
        ab.main(["HEAD", ".", "--runs", "1", "--warmup", "0", "--", str(bad)])
    (r / "src" / "speed.py").write_text("raise RuntimeError('broken side')\n")
    with pytest.raises(SystemExit, match="broken side"):
        ab.main(["HEAD", ".", "--runs", "1", "--warmup", "0", "--", str(script)])


def test_script_runs_as_a_command():
    proc = subprocess.run([sys.executable, str(AB), "a", "b"], capture_output=True, text=True)
    assert proc.returncode == 2 and "usage" in proc.stderr
