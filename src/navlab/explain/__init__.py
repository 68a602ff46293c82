"""A search, step by step, as the textbooks write it (``navlab explain``).

:func:`explain` runs one of navlab's own compiled graph-search kernels
(:mod:`navlab.planners.graph._core`) *one expansion per call*. The kernels are
resumable and keep all their state in arrays (costs ``g``, ``parent`` links,
``seen`` generation stamps, the priority queue), so between two calls the state can
be read: the node taken from OPEN, the neighbours it generated (newly stamped) or
updated (``g`` lowered, or for DFS re-parented), the OPEN list in the order the queue
would hand its nodes out (ties included), and CLOSED. No second, teaching-only search
is involved: the kernel, the queue and its tie-breaking are those that
:func:`navlab.plan` runs with the same arguments, and :func:`explain` checks that
the path it traces back through the parents is the one :func:`navlab.plan` returns.

What the queues order by (``f = wg * g + wh * h``):

==================  ===================================================================
planner             OPEN is
==================  ===================================================================
bfs                 a FIFO queue (oldest first)
dfs                 a LIFO stack (newest first; neighbours pushed E, W, S, N, SE, SW,
                    NE, NW in reverse, so E is tried first); a node may be re-parented
                    by every expansion that reaches it until it is expanded
dijkstra            a bucket queue on ``floor(g)`` (Dial), newest first within a bucket,
                    or a heap on ``g`` when cell costs exceed 64
greedy              a heap on ``h``; among equal keys the older entry first (heap order)
astar               with integer keys (4-connected, or diagonal cost 1, no cost layer)
                    a bucket queue on ``f``, newest first among equal ``f``; otherwise a
                    4-ary heap on ``f`` whose pushes climb above equal keys
jps                 a 4-ary heap on ``f = g + h`` (octile) over *jump points*, older
                    first among equal keys; a step's generated nodes are the jump points
                    found from the node taken, listed by direction (E, W, S, N, SE, SW,
                    NE, NW), each with the jump point it came from as parent
==================  ===================================================================

The OPEN order reported is the order of successive pops from a copy of the queue as
it stands, so it is exactly the order in which the kernel would expand those nodes
if nothing new arrived; the next step's node is always the head of the previous
step's OPEN (:func:`explain` checks this).

Examples
--------
>>> import numpy as np
>>> from navlab import GridMap
>>> t = explain(GridMap.from_occupancy(np.zeros((1, 3), bool)), (0, 0), (2, 0), "bfs")
>>> [s.node.cell for s in t.steps], t.cost
([(0, 0), (1, 0), (2, 0)], 2.0)
>>> [e.cell for e in t.steps[0].generated], [e.cell for e in t.steps[0].open]
([(1, 0)], [(1, 0)])
"""

from navlab.explain.text import format_trace
from navlab.explain.trace import (
    ALGORITHMS,
    MAX_TRACE_CELLS,
    Entry,
    Step,
    Trace,
    Update,
    explain,
    open_cells,
)

__all__ = [
    "ALGORITHMS",
    "MAX_TRACE_CELLS",
    "Entry",
    "Step",
    "Trace",
    "Update",
    "explain",
    "format_trace",
    "open_cells",
]
