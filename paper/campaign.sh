#!/usr/bin/env bash
# The reproduction campaign at the paper's step counts (results/REPORT.md says what each item shows).
#
#   paper/campaign.sh SWEEP_DIR
#
# Every item is a named budget of a spec in paper/, trained into one shared sweep folder, so a
# run that two artefacts share (same configuration, same run id) is trained once and read by both.
# A sweep resumes where it stopped: rerunning this script continues the campaign, skipping every
# finished run. On a fresh machine (or where SWEEP_DIR was lost) it first copies the committed
# finished process folders of results/ARTEFACT/BUDGET/sweep (the four artefacts) into
# SWEEP_DIR/procs: they hold no checkpoints, and finished runs need none, so it continues from the
# committed results. RESULTS (default results) is where they are looked for.
#
# Each budget's members per process is sized so that one process finishes within a working
# session of about 3 hours: the campaign's machine does not always keep its files between
# sessions (once it lost every checkpoint), and a process that ends within a session loses
# nothing then. Where the files are kept, a process stopped at a session's end resumes from its
# last checkpoint when this script is run again. Whole
# runs measured so far (CPU time of finished processes, one torch thread): Drawbridge HAC at K = 7
# about 2,100 agent-env-steps/s, at K = 25 about 1,450. `asrd reproduce ARTEFACT --budget B` prints
# each item's remaining cost from these measurements where they exist.
#
# bash reads a script as it runs it: edit this file only while no campaign.sh runs (to change a
# running campaign, stop the driver but not its sweep, and start the edited script once that sweep ends).
# JOBS (default 2) is the processes each item runs side by side: JOBS=1 leaves the other core to
# paper/platforms.sh, the Platforms campaign (5 M-step runs, two members per process, about 7 h (HiTS)
# to 13 h (HAC) of one core each, trained in pieces: each run checkpoints every 10 minutes of wall time).
set -uo pipefail
cd "$(dirname "$0")/.."
sweep_dir=${1:?usage: paper/campaign.sh SWEEP_DIR}
asrd=${ASRD:-asrd}
source paper/committed.sh
for committed in "${RESULTS:-results}"/{table1,table2,figure4,figure5,asrd_gap}/*/sweep; do
    seed_sweep "$committed" "$sweep_dir"
done

item() {  # item SPEC BUDGET
    echo "$(date -Is) start $1 --budget $2"
    "$asrd" sweep "paper/$1.yaml" --budget "$2" -j "${JOBS:-2}" --out "$sweep_dir"
    local rc=$?
    echo "$(date -Is) end $1 --budget $2 (exit $rc)"
}

item table1 drawbridge-hac               # 1. Table 1, Drawbridge HAC, the whole block (100 runs)
item table1 drawbridge-hac-m1-10seeds    # 1b. seeds 5-9 of the headline cells (15 runs)
item table2 drawbridge-hac               # 4. Table 2, Drawbridge HAC, windows 50 / 500 (10 runs)
item figure4 paper                       # 2. Figure 4, UR5Reacher (60 runs)
item table1 pendulum-m1                  # 3. Table 1, Pendulum, multiplier 1 (40 runs; HiTS's stopped processes again)
# issue 33: three readings of the paper (and, added later, one choice of the original code) that could explain why ASRD's gain does not reproduce here
# (criteria fixed before the runs: paper/asrd_gap_criteria.yaml), trained before issue 32's items:
# their 8.6 core-hours close an issue where issue 32's need about 42; the two cheaper hypotheses first
item asrd_gap joint                      # 5. srd_rule joint on UR5Reacher HAC x 0.1 and Drawbridge HAC m 1
item asrd_gap deterministic-tests        # 6. deterministic subgoal tests on the same two cells
# (2026-12-24: q-order's q = 0.5 at x 0.1 trained first, alone, so that its G1 verdict came in; then the
# fourth hypothesis, whose G1 and G2 are judged, before q-order's x 0.25 cells, which are shown, not judged)
item asrd_gap terminal-penalties         # 7. the HAC paper's gamma = 0 for penalty transitions, on both cells, fixed SRD beside
item asrd_gap q-order                    # 8. UR5Reacher HAC ASRD q = 0.25, 0.5 at goal tolerance x 0.1, x 0.25
# issue 32: the rest of the paper that two cores afford, in its order
item table1 drawbridge-hits-m1           # 9. Table 1, Drawbridge HiTS, multiplier 1, 5 seeds (20 runs)
item table2 hits                         # 10. Table 2, HiTS windows 50 / 500 on Drawbridge, Pendulum, UR5Reacher
item table2 hac-pendulum-ur5reacher      # 11. Table 2, HAC windows 50 / 500 on Pendulum and UR5Reacher
item table1 ur5reacher-m1-all            # 12. Table 1, UR5Reacher, multiplier 1, every SRD variant
item table1 multipliers-drawbridge-hits  # 13. the multiplier columns beyond Drawbridge HAC
item table1 multipliers-pendulum-hits
item table1 multipliers-pendulum-hac
item table1 multipliers-ur5reacher-hits
item table1 multipliers-ur5reacher-hac
