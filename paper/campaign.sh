#!/usr/bin/env bash
# The reproduction campaign at the paper's step counts (results/REPORT.md says what each item shows).
#
#   paper/campaign.sh SWEEP_DIR
#
# Every item is a named budget of a spec in paper/, trained into one shared sweep folder, so a
# run that two artefacts share (same configuration, same run id) is trained once and read by both.
# A sweep resumes where it stopped: rerunning this script continues the campaign.
# Order: item 1 on both cores; then two lanes of one core each, Platforms (Figure 5 and Table 1's
# Platforms cells) beside the rest of the campaign.
#
# Measured in the first hour of item 1: a 25-member Drawbridge HAC process trains about 940
# agent-env-steps/s with another process on the second core, 5.5x below the benchmark of
# results/benchmarks/throughput.md (which times a window before the top level learns and without
# evaluations or checkpoints). Scaled by that factor, items 1-5 need about 44 h on two cores, more
# than the 30 h the campaign affords, so items 3 and 5 (Pendulum, Drawbridge HiTS; about 19 h) are
# not run; Platforms HiTS alone needs about 46 h on one core, so Platforms HAC (about 70 h) is not
# run either. Their lines stay below, commented out, with their cost.
set -uo pipefail
cd "$(dirname "$0")/.."
sweep_dir=${1:?usage: paper/campaign.sh SWEEP_DIR}
asrd=${ASRD:-asrd}

item() {  # item SPEC BUDGET JOBS
    echo "$(date -Is) start $1 --budget $2 -j $3"
    "$asrd" sweep "paper/$1.yaml" --budget "$2" -j "$3" --out "$sweep_dir"
    echo "$(date -Is) end $1 --budget $2 (exit $?)"
}

item table1 drawbridge-hac 2                      # 1. Table 1, Drawbridge HAC, whole block (100 runs)
(
    item figure5 hits-3seeds 1                    # Platforms HiTS, fixed vs q = 0.5, seeds 0-2
    # item figure5 hac-3seeds 1                   # Platforms HAC, fixed vs q = 0.5, seeds 0-2: ~70 h, not run
) &
(
    item figure4 paper 1                          # 2. Figure 4, UR5Reacher (60 runs)
    item table2 drawbridge-hac 1                  # 4. Table 2, Drawbridge HAC, windows 50 / 500
    # item table1 pendulum-m1 1                   # 3. Table 1, Pendulum, multiplier 1 (40 runs): ~9 h, not run
    # item table1 drawbridge-hits-m1 1            # 5. Table 1, Drawbridge HiTS, multiplier 1, seeds 0-2: ~10 h, not run
) &
wait
