#!/usr/bin/env bash
# The Platforms campaign (issue 30) at the paper's step counts, one process at a time on one core:
#
#   paper/platforms.sh SWEEP_DIR
#
# Figure 5's runs are Table 1's Platforms multiplier-1 cells (same run ids), two members per
# process (paper/figure5.yaml says why): each 5 M-step process needs about 7 hours of one core (HiTS,
# measured on whole runs: the first 2-member process reached 2 M env steps per member in 2.7 h) to
# 13 h (HAC at batch 1024, estimated), so it is trained in pieces over a few
# sessions: every run checkpoints after 10 minutes of wall time (--checkpoint-minutes) and not by
# rounds (--checkpoint-every 1000000: a checkpoint holds about 0.75 GB per member, and writing one
# every 20th round took about 16 % of a 6-member process's core), and running this script again
# resumes each unfinished process from its newest
# checkpoint; finished runs are skipped. How often a run checkpoints is no part of its id. On a fresh
# machine it first copies the committed finished process folders (no checkpoints needed).
# `asrd sweep paper/figure5.yaml --budget hits-3seeds --dry-run --out SWEEP_DIR` shows how far each
# unfinished process has trained and the wall time it still needs at its pace so far.
set -uo pipefail
cd "$(dirname "$0")/.."
sweep_dir=${1:?usage: paper/platforms.sh SWEEP_DIR}
asrd=${ASRD:-asrd}
source paper/committed.sh
for committed in "${RESULTS:-results}"/{table1,figure5}/*/sweep; do
    seed_sweep "$committed" "$sweep_dir"
done

item() {  # item SPEC BUDGET
    echo "$(date -Is) start $1 --budget $2"
    "$asrd" sweep "paper/$1.yaml" --budget "$2" -j 1 --out "$sweep_dir" --checkpoint-every 1000000 --checkpoint-minutes 10
    local rc=$?
    echo "$(date -Is) end $1 --budget $2 (exit $rc)"
}

item figure5 hits-3seeds        # 1. HiTS, fixed SRD vs ASRD q = 0.5, seeds 0-2 (6 runs, 3 processes)
item figure5 hac-3seeds         # 2. HAC, the same (6 runs; batch 1024)
item figure5 paper-5seeds       # 3. seeds 3-4 of both
item table1 platforms-m1-all    # 4. Table 1's other Platforms cells at multiplier 1 (q = 0.1, 0.25)
