#!/usr/bin/env bash
# The result runs of ASRD on Gymnasium-Robotics' mazes beside the flat SAC + HER baseline.
#
#   benchmarks/external_campaign.sh OUT_DIR [POINTMAZE_STEPS] [ANTMAZE_STEPS]
#
# PointMaze_UMaze-v3: HAC and HiTS, each with fixed SRD and ASRD (q = 0.1), 5 seeds as the 5 members
# of one process, and SAC + HER, one process per seed. AntMaze_UMaze-v5: HiTS fixed vs ASRD (q = 0.1)
# and SAC + HER, 3 seeds. Two lanes of one core each; a flat agent costs about 20x an asrd agent per
# env step (about 30 env steps per CPU second here), so the lanes split the flat runs: lane 1 runs the
# asrd runs, two AntMaze flat seeds and one PointMaze flat seed, lane 2 the other flat seeds (about
# 9-10 h each at the default budgets on this machine). The default budget is 200k env steps on both
# mazes: the longest run, a flat one, then takes under 2 h on one core, so every run can end (and be
# committed) on a machine that keeps its files only for a few hours.
# Every run resumes bit-identically where it stopped (rerun the script), a flat-baseline run from its
# last checkpoint (every 20k env steps). Needs the extras: pip install -e '.[robotics,baselines]'.
# Commit OUT_DIR/runs (without checkpoints), the tables and the curves to results/external/;
# `asrd report` then writes REPORT.md's section on envs outside the paper from them. A run already
# committed under results/external/runs/ is not trained again when OUT_DIR lost it: its folder is
# seeded from the committed copy (a finished run needs no checkpoints), so commit each run as it ends.
set -uo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: benchmarks/external_campaign.sh OUT_DIR [POINTMAZE_STEPS] [ANTMAZE_STEPS]}
pm_steps=${2:-200000}
am_steps=${3:-200000}
asrd=${ASRD:-asrd}
python=${PYTHON:-python}
pm=PointMaze_UMaze-v3
am=AntMaze_UMaze-v5

committed_runs=${COMMITTED_RUNS:-results/external/runs}
source paper/committed.sh

hier() {  # hier ENV ALGO SEEDS STEPS NAME [--quantile Q]
    local env=$1 algo=$2 seeds=$3 steps=$4 name=$5
    shift 5
    seed_dir "$committed_runs/$name" "$out/runs/$name"
    echo "$(date -Is) start $name"
    "$asrd" train --env-id "$env" --algo "$algo" --seeds "$seeds" --steps "$steps" --quiet "$@" --out "$out/runs/$name"
    local rc=$?
    echo "$(date -Is) end $name (exit $rc)"
}

flat() {  # flat ENV SEED STEPS NAME
    seed_dir "$committed_runs/$4" "$out/runs/$4"
    echo "$(date -Is) start $4"
    "$python" benchmarks/flat_baseline.py --env-id "$1" --seed "$2" --steps "$3" --out "$out/runs/$4"
    local rc=$?
    echo "$(date -Is) end $4 (exit $rc)"
}

(
    hier $pm hac 0-4 "$pm_steps" pointmaze-hac-fixed
    hier $pm hac 0-4 "$pm_steps" pointmaze-hac-q0.1 --quantile 0.1
    hier $pm hits 0-4 "$pm_steps" pointmaze-hits-fixed
    hier $pm hits 0-4 "$pm_steps" pointmaze-hits-q0.1 --quantile 0.1
    hier $am hits 0-2 "$am_steps" antmaze-hits-fixed
    hier $am hits 0-2 "$am_steps" antmaze-hits-q0.1 --quantile 0.1
    for seed in 0 1; do flat $am $seed "$am_steps" "antmaze-sac_her-s$seed"; done
    flat $pm 4 "$pm_steps" pointmaze-sac_her-s4
) &
(
    for seed in 0 1 2 3; do flat $pm $seed "$pm_steps" "pointmaze-sac_her-s$seed"; done
    flat $am 2 "$am_steps" antmaze-sac_her-s2
) &
wait

for env in pointmaze antmaze; do
    "$asrd" summarize "$out"/runs/$env-* --by-method --out "$out/$env-final.md"
    "$asrd" plot curves "$out"/runs/$env-* --panels none --title "$env: eval success vs env steps" \
        --out "$out/$env-curves-steps.png"
    "$asrd" plot curves "$out"/runs/$env-* --panels none --x wall_time_s --title "$env: eval success vs wall-clock" \
        --out "$out/$env-curves-wallclock.png"
done
