#!/usr/bin/env bash
# The baselines' update speed, one family after another in one run, at the quick and the paper sizes (walker's shapes):
# IQL (the offline RL step of MR, OPRL, LiRE and CLARIFY), the BT reward ensemble (MLP and transformer), DPPO (policy
# and preference predictor), OPPO (encoder-policy + z* step, and one acting step). Run it alone: nothing else on the
# machine, or the numbers measure the other work too.
#   bash bench/baselines.sh [THREADS]        # default 1 thread: what a stage of `make reproduce` gets (two at a time)
set -uo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
T=${1:-1}
export OMP_NUM_THREADS=$T GOMP_SPINCOUNT=${GOMP_SPINCOUNT:-10000}
echo "# $(date -u +%FT%TZ) $(git rev-parse --short HEAD 2>/dev/null) $(nproc --all) cores, $T thread(s)"
$PY bench/iql_update.py --presets quick paper --threads "$T" --steps 200
$PY bench/bt_update.py --presets quick paper --archs mlp --threads "$T" --steps 10 --repeats 3
# the transformer reward model is ~30x slower per update than the MLP (8 s at quick sizes): a few updates suffice
$PY bench/bt_update.py --presets quick paper --archs transformer --threads "$T" --steps 2 --repeats 1
$PY bench/dppo_update.py --presets quick paper --threads "$T" --steps 30 --pred-steps 5
$PY bench/oppo_update.py --presets quick paper --threads "$T" --steps 20
