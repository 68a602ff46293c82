"""The demo compiles JPS's kernels in a second process only when the cache lacks them."""

from __future__ import annotations

import numpy as np

import navlab.core.jit as jit
from navlab import GridMap, compare
from navlab.bench import demo


def test_jps_is_compiled_aside_only_on_a_cache_without_its_kernels(monkeypatch, tmp_path):
    # the suite's own cache: JPS's kernels are there once JPS has run as the demo runs it
    g = GridMap.from_occupancy(np.zeros((4, 5), dtype=bool))
    for record in (True, False):
        compare(g, (0, 0), (4, 3), ["jps"], record=record)
    assert demo._compile_jps_aside() is None
    # an empty cache: a second process compiles them
    monkeypatch.setattr(jit, "cache_dir", lambda: str(tmp_path))
    proc = demo._compile_jps_aside()
    assert proc is not None
    proc.kill()
    proc.wait()
    # no cache directory at all (numba's cache off): nothing to fill, no process
    monkeypatch.setattr(jit, "cache_dir", lambda: None)
    assert demo._compile_jps_aside() is None


def test_the_wait_does_the_later_work_meanwhile_only_while_the_process_runs():
    import subprocess
    import sys

    done = []
    slow = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(0.5)"])
    demo._join(slow, lambda: done.append("warm"))
    assert done == ["warm"] and slow.returncode == 0
    fast = subprocess.Popen([sys.executable, "-c", "pass"])
    fast.wait()
    demo._join(fast, lambda: done.append("again"))
    assert done == ["warm"]
    demo._join(None, lambda: done.append("none"))
    assert done == ["warm"]
