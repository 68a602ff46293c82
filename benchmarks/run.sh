#!/usr/bin/env bash
# Install navlab and the peer libraries into benchmarks/.venv, then run the speed
# benchmark:   bash benchmarks/run.sh [--quick] [--queries N] [--out DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet -e "$here/.." pyastar2d tcod pathfinding networkx
exec "$venv/bin/python" "$here/bench_speed.py" "$@"
