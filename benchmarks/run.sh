#!/usr/bin/env bash
# Install navlab and the peer libraries into benchmarks/.venv, then run a benchmark:
#   bash benchmarks/run.sh [--quick] [--queries N] [--out DIR]      # grid speed (bench_speed.py)
#   bash benchmarks/run.sh continuous [--budget S] [--queries N]    # continuous planners vs OMPL
#   bash benchmarks/run.sh local [--repeat N]                       # local controllers, DWA vs
#                                                                   #   python-motion-planning 2.x
#   bash benchmarks/run.sh moving [--variants N] [--families a,b]   # moving obstacles: every
#                                                                   #   controller vs IR-SIM's rvo
#   bash benchmarks/run.sh nonholonomic [--budgets 0.5,2]           # a car: Hybrid A* vs OMPL's
#                                                                   #   RRT* and BIT* (SE(2))
# (re-planning and value iteration: benchmarks/run_replan.sh, whose peer needs its own venv)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --upgrade pip
if [ "${1:-}" = "moving" ]; then
    # navlab and IR-SIM only (the grid and sampling peers are not needed here)
    shift
    "$venv/bin/python" -m pip install --quiet -e "$here/.." "ir-sim>=2,<3"
    exec "$venv/bin/python" "$here/bench_moving.py" "$@"
fi
"$venv/bin/python" -m pip install --quiet -e "$here/.." pyastar2d tcod pathfinding networkx ompl \
    "python-motion-planning>=2,<3"
if [ "${1:-}" = "local" ]; then
    shift
    exec "$venv/bin/python" "$here/bench_local.py" "$@"
fi
if [ "${1:-}" = "nonholonomic" ]; then
    shift
    exec "$venv/bin/python" "$here/bench_nonholonomic.py" "$@"
fi
if [ "${1:-}" = "continuous" ]; then
    shift
    exec "$venv/bin/python" "$here/bench_continuous.py" "$@"
fi
exec "$venv/bin/python" "$here/bench_speed.py" "$@"
