#!/usr/bin/env bash
# The runs beyond the paper that results/REPORT.md reports ("Adaptive, or just tighter?" and
# "q without a grid"), on the cells where the campaign (paper/campaign.sh) knows the answer.
#
#   paper/beyond.sh OUT_DIR
#
# 1. Final-ε controls of Figure 4's precise-goal ASRD cells (UR5Reacher, q = 0.1, goal tolerance
#    × 0.25 and × 0.1, HAC and HiTS, 5 seeds): read from the committed results/figure4/paper/sweep,
#    so Figure 4 must be committed first. Two processes at a time.
# 2. `asrd tune-q` with candidates 0.05, 0.1, 0.25, 0.5, 0.75 and seeds 0-2 on Drawbridge HAC and
#    UR5Reacher HAC at goal tolerance × 0.25 and Pendulum HAC (multiplier 1), one after the other,
#    each on both cores (`-j 2`: the candidates × seeds split over two processes). A tuning whose
#    chosen q the campaign's grid of that setting did not run is confirmed (`--confirm-seeds 3-7`:
#    the chosen q trained to the end on five seeds the tuning did not use, also with `-j 2`) before
#    the next item starts. About 2.5 h for UR5Reacher and 1.5 h for Pendulum on this machine.
# 3. Table 1's Pendulum HAC cells at multiplier 1 (budget pendulum-hac-m1, 20 runs), so that the
#    Pendulum tuning's choice can be checked against the grid (the campaign lists them as not run):
#    trained into OUT_DIR/sweep as processes of 5 members, two at a time: a process then ends in about
#    1.7 h here, inside one sitting of a machine that keeps its files only for hours (a process of
#    8 members needs 1.6x the env steps, and ran slower per env step in its first fifth).
#
# Everything resumes where it stopped when the script is run again; a finished item trains nothing.
# An item already committed (results/ablate/ur5reacher-precise, results/tune/NAME, the finished
# processes of results/table1/pendulum-hac-m1/sweep) is not trained again when OUT_DIR lost it: the
# ablation is skipped, and a tuning's folder or a sweep's finished process is seeded from its
# committed copy (a finished run needs no checkpoints), so only what is missing trains. RESULTS
# (default results) is where the committed items are looked for.
# Commit OUT_DIR/ablate-NAME to results/ablate/NAME and OUT_DIR/tune-NAME to results/tune/NAME without checkpoints,
# and the Pendulum cells with `asrd reproduce table1 --budget pendulum-hac-m1 --sweep-dir OUT_DIR/sweep`.
set -uo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: paper/beyond.sh OUT_DIR}
asrd=${ASRD:-asrd}
results=${RESULTS:-results}
source paper/committed.sh

step() {  # step NAME COMMAND...
    echo "$(date -Is) start $1"
    "${@:2}"
    local rc=$?
    echo "$(date -Is) end $1 (exit $rc)"
}

tune() {  # tune ENV TOLERANCE_SCALE NAME GRID_QUANTILES
    seed_dir "$results/tune/${3#tune-}" "$out/$3" run/DONE
    step "$3" "$asrd" tune-q --env "$1" --algo hac --quantiles 0.05,0.1,0.25,0.5,0.75 --seeds 0-2 \
        --goal-tolerance-scale "$2" -j 2 --out "$out/$3"
    # a chosen q the campaign's grid (GRID_QUANTILES) did not run: confirm it on 5 seeds the tuning did not use
    local chosen
    chosen=$("${PYTHON:-python}" -c "import json, sys; print(json.load(open(sys.argv[1]))['chosen_quantile'])" \
        "$out/$3/tune.json") || return
    case ",$4," in
        *",$chosen,"*) ;;
        *) step "$3-confirm" "$asrd" tune-q --env "$1" --algo hac --quantiles 0.05,0.1,0.25,0.5,0.75 --seeds 0-2 \
               --goal-tolerance-scale "$2" --confirm-seeds 3-7 -j 2 --out "$out/$3" ;;
    esac
}

[ -e "$results/ablate/ur5reacher-precise/final_eps.md" ] ||
    step ablate-ur5reacher-precise "$asrd" ablate final-eps results/figure4/paper/sweep --where quantile=0.1 \
    --where goal_tolerance_scale=0.25,0.1 -j 2 --out "$out/ablate-ur5reacher-precise"
tune drawbridge 1 tune-drawbridge-hac 0.1,0.25,0.5
tune ur5reacher 0.25 tune-ur5reacher-hac-tol0.25 0.1
tune pendulum 1 tune-pendulum-hac 0.1,0.25,0.5
seed_sweep "$results/table1/pendulum-hac-m1/sweep" "$out/sweep"
step table1-pendulum-hac-m1 "$asrd" sweep paper/table1.yaml --budget pendulum-hac-m1 -j 2 --out "$out/sweep"
