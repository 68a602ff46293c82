"""Every example in the README and on the docs pages runs as written (issue 25, item 3).

The shell blocks (```` ```bash ```` in Markdown, ``.. code-block:: bash`` in reST) and
the Python blocks of a document run in order, from one empty temporary directory, as a
user would type them: each command line must exit with the code its trailing
``# exit N`` comment promises (0 without one), and a ``cd`` carries over to the next
line; a Python block must exit 0 and print what its ``# prints: TEXT`` comments say. A block that must not run (a synopsis with placeholders, an install) is marked
in the source just before it, with the reason: ``<!-- not-run: REASON -->`` in
Markdown, ``.. not-run: REASON`` in reST.

A second test builds the wheel and checks that every example file the README uses is
in it, so the README holds on a non-editable install too.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import zipfile
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"


@dataclass
class Block:
    lang: str  # "bash" or "python"
    code: str
    line: int  # where the block starts in its file (1-based)
    skip: str | None  # the not-run reason


def markdown_blocks(text: str) -> list[Block]:
    blocks, lines = [], text.splitlines()
    i = 0
    while i < len(lines):
        m = re.match(r"^```(\w+)\s*$", lines[i])
        if m:
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            prev = next((ln for ln in reversed(lines[:i]) if ln.strip()), "")
            skip = re.match(r"^<!--\s*not-run:\s*(.*?)\s*-->$", prev.strip())
            if m[1] in ("bash", "python"):
                blocks.append(Block(m[1], "\n".join(lines[i + 1:j]) + "\n", i + 1,
                                    skip[1] if skip else None))
            i = j
        i += 1
    return blocks


def rst_blocks(text: str) -> list[Block]:
    blocks, lines = [], text.splitlines()
    for i, ln in enumerate(lines):
        m = re.match(r"^(\s*)\.\. code-block::\s*(bash|python)\s*$", ln)
        if not m:
            continue
        indent = len(m[1])
        j = i + 1
        while j < len(lines) and (lines[j].strip().startswith(":") or not lines[j].strip()):
            j += 1  # options and the blank line
        body = []
        while j < len(lines) and (not lines[j].strip() or
                                  len(lines[j]) - len(lines[j].lstrip()) > indent):
            body.append(lines[j])
            j += 1
        code = "\n".join(body).strip("\n")
        pad = min((len(b) - len(b.lstrip()) for b in body if b.strip()), default=0)
        code = "\n".join(b[pad:] for b in code.splitlines())
        prev = next((p for p in reversed(lines[:i]) if p.strip()), "")
        skip = re.match(r"^\s*\.\. not-run:\s*(.*)$", prev)
        blocks.append(Block(m[2], code + "\n", i + 1, skip[1] if skip else None))
    return blocks


def shell_lines(code: str) -> list[tuple[str, int]]:
    """The block's commands (continuations joined) with the exit code each promises."""
    out, buf = [], ""
    for raw in code.splitlines():
        if raw.rstrip().endswith("\\"):
            buf += raw.rstrip()[:-1] + " "
            continue
        line = (buf + raw).strip()
        buf = ""
        if not line or line.startswith("#"):
            continue
        m = re.search(r"#\s*exit\s+(\d+)\s*$", line)
        out.append((line, int(m[1]) if m else 0))
    return out


def script(blocks: list[Block], source: str) -> str:
    """One bash script that runs the document's blocks and stops at the first broken one."""
    parts = ["set -u"]
    for b in blocks:
        if b.skip is not None:
            continue
        if b.lang == "bash":
            for cmd, want in shell_lines(b.code):
                quoted = cmd.replace("'", "'\\''")
                parts.append(
                    f"{cmd}\nrc=$?\nif [ $rc -ne {want} ]; then echo '{source}:{b.line}: "
                    f"exit '$rc' (promised {want}): {quoted}' >&2; exit 99; fi")
        else:
            out = f".navlab-block-{b.line}.out"
            parts.append(f"python - > {out} 2>&1 <<'NAVLAB_PY_EOF'\n{b.code}NAVLAB_PY_EOF\n"
                         f"rc=$?\ncat {out}\n"
                         f"if [ $rc -ne 0 ]; then echo '{source}:{b.line}: python block "
                         f"exit '$rc >&2; cat {out} >&2; exit 99; fi")
            # a line's "# prints: TEXT" promises TEXT in the block's output
            for want in re.findall(r"#\s*prints:\s*(.+?)\s*$", b.code, re.M):
                quoted = want.replace("'", "'\\''")
                parts.append(f"grep -qF -- '{quoted}' {out} || {{ echo '{source}:{b.line}: "
                             f"the output lacks: {quoted}' >&2; exit 99; }}")
    return "\n".join(parts) + "\n"


def documents() -> list[Path]:
    pages = sorted(p for p in DOCS.rglob("*.rst") if "_build" not in p.parts
                   and "generated" not in p.parts and "auto_tutorials" not in p.parts)
    return [ROOT / "README.md", *pages]


def blocks_of(path: Path) -> list[Block]:
    text = path.read_text()
    return markdown_blocks(text) if path.suffix == ".md" else rst_blocks(text)


RUNNABLE = [p for p in documents() if any(b.skip is None for b in blocks_of(p))]


def test_the_readme_has_runnable_blocks_and_every_skip_has_a_reason():
    readme = blocks_of(ROOT / "README.md")
    assert sum(b.skip is None for b in readme) >= 5
    for path in documents():
        for b in blocks_of(path):
            assert b.skip is None or b.skip.strip(), f"{path}:{b.line}: not-run without a reason"


def test_the_parsers_read_what_they_should():
    md = "x\n<!-- not-run: synopsis -->\n```bash\nnavlab plan MAP\n```\n```bash\na \\\n b # exit 1\n```\n"
    got = markdown_blocks(md)
    assert [(b.skip, b.lang) for b in got] == [("synopsis", "bash"), (None, "bash")]
    assert shell_lines(got[1].code) == [("a   b # exit 1", 1)]
    rst = ("Text\n\n.. not-run: placeholders\n\n.. code-block:: bash\n\n   navlab X\n\n"
           ".. code-block:: python\n   :caption: c\n\n   import navlab\n   print(1)\n\nafter\n")
    got = rst_blocks(rst)
    assert [(b.skip, b.lang, b.code) for b in got] == [
        ("placeholders", "bash", "navlab X\n"), (None, "python", "import navlab\nprint(1)\n")]


def test_a_broken_example_is_caught(tmp_path):
    """The runner fails a line whose exit code is not the promised one, or a wrong print."""
    s = script([Block("bash", "true\nfalse  # exit 1\ntrue  # exit 1\n", 3, None)], "X.md")
    p = subprocess.run(["bash", "-c", s], cwd=tmp_path, capture_output=True, text=True)
    assert p.returncode == 99 and "X.md:3: exit 0 (promised 1): true" in p.stderr
    good = Block("python", "print(6 * 7)  # prints: 42\n", 5, None)
    bad = Block("python", "print(6 * 9)  # prints: 42\n", 8, None)
    ok = subprocess.run(["bash", "-c", script([good], "Y.md")], cwd=tmp_path,
                        capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    p = subprocess.run(["bash", "-c", script([bad], "Y.md")], cwd=tmp_path,
                       capture_output=True, text=True)
    assert p.returncode == 99 and "Y.md:8: the output lacks: 42" in p.stderr


@pytest.mark.parametrize("path", RUNNABLE, ids=[str(p.relative_to(ROOT)) for p in RUNNABLE])
def test_examples_run_as_written(path, tmp_path):
    env = dict(os.environ)
    env["PATH"] = os.path.dirname(sys.executable) + os.pathsep + env.get("PATH", "")
    env["MPLBACKEND"] = "Agg"
    env.pop("PYTHONPATH", None)
    s = script(blocks_of(path), str(path.relative_to(ROOT)))
    p = subprocess.run(["bash", "-c", s], cwd=tmp_path, env=env, capture_output=True,
                       text=True, timeout=900, stdin=subprocess.DEVNULL)
    assert p.returncode == 0, p.stderr[-3000:]
    assert "Traceback" not in p.stderr, p.stderr[-3000:]


def test_the_wheel_ships_every_file_the_readme_uses(tmp_path):
    """The README's files come from ``navlab examples``: they must be in the wheel."""
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps",
                    "-q", "-w", str(tmp_path), str(ROOT)], check=True, timeout=300,
                   capture_output=True)
    (wheel,) = tmp_path.glob("navlab-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    from navlab import examples

    for e in examples.EXAMPLES:
        for where in (e.where, *e.companions):
            assert f"navlab/data/{where}" in names, where
    assert any(n.startswith("navlab/data/scenarios/u-trap") for n in names)
    readme = (ROOT / "README.md").read_text()
    for e in examples.EXAMPLES:
        if e.name in readme:
            assert f"navlab/data/{e.where}" in names
