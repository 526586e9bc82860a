#!/usr/bin/env bash
# A progress snapshot of a campaign folder's unfinished processes, to commit after each piece of
# training (issue 30): a lost checkpoint folder then costs training time, not what was learnt.
#
#   paper/snapshot.sh SWEEP_DIR NAME
#
# Copies every process folder of SWEEP_DIR/procs that has started and is not finished (no DONE)
# into results/progress/NAME/sweep/procs, without its checkpoints, replacing the previous
# snapshot of that process, writes `asrd sweep ... --dry-run`'s figures for each (env steps, share
# of the budget, wall time, time left at its pace) to results/progress/NAME/status.txt, and renders
# the learning curves into results/progress/NAME/curves.png. Nothing here is a result: no table or
# verdict reads results/progress.
#
# A process that trained again from zero (its checkpoints were lost) has a new first start in
# starts.jsonl. Its earlier snapshot is then not replaced but moved, as it was, to
# results/progress/NAME-lost-DATE (with its own status.txt and curves.png), so that what the lost
# training showed stays in the tree beside the training that replaces it; where that folder already
# holds the process (a second loss that day), to NAME-lost-DATE-HHMM.
set -euo pipefail
cd "$(dirname "$0")/.."
sweep_dir=${1:?usage: paper/snapshot.sh SWEEP_DIR NAME}
name=${2:?usage: paper/snapshot.sh SWEEP_DIR NAME}
asrd=${ASRD:-asrd}
out="results/progress/$name"
mkdir -p "$out/sweep/procs"
copied=0
lost_dirs=()
for proc in "$sweep_dir"/procs/*/; do
    proc=${proc%/}
    [ -e "$proc/config.yaml" ] && [ ! -e "$proc/DONE" ] || continue
    dest="$out/sweep/procs/$(basename "$proc")"
    if [ -e "$dest/starts.jsonl" ] && [ "$(head -n 1 "$dest/starts.jsonl")" != "$(head -n 1 "$proc/starts.jsonl")" ]; then
        lost="results/progress/$name-lost-$(date +%F)"
        # a second loss of the same process on the same day keeps the first's snapshot too
        [ ! -e "$lost/sweep/procs/$(basename "$proc")" ] || lost="$lost-$(date +%H%M)"
        mkdir -p "$lost/sweep/procs" && rm -rf "$lost/sweep/procs/$(basename "$proc")"
        mv "$dest" "$lost/sweep/procs/" && lost_dirs+=("$lost")
        echo "$(basename "$proc") trained again from zero: its earlier snapshot moved to $lost"
    fi
    tmp="$dest.tmp"
    rm -rf "$tmp" && mkdir -p "$tmp"
    tar -C "$proc" --exclude=./checkpoints --exclude=./.lock -cf - . | tar -C "$tmp" -xf -
    rm -rf "$dest" && mv "$tmp" "$dest"
    copied=$((copied + 1))
done
# a process that finished since the last snapshot is a result now (results/ARTEFACT/BUDGET): drop it here
for snap in "$out"/sweep/procs/*/; do
    snap=${snap%/}
    [ -d "$snap" ] && [ -e "$sweep_dir/procs/$(basename "$snap")/DONE" ] && rm -rf "$snap"
done
echo "$copied unfinished processes of $sweep_dir copied into $out/sweep/procs"
describe() {  # describe DIR [LINE]: DIR/status.txt (LINE, then each process's progress) and DIR/curves.png
    { [ -z "${2:-}" ] || echo "$2"; "${PYTHON:-python}" - "$1"; } > "$1/status.txt" <<'PY'
import sys, time
from pathlib import Path
import yaml
from asrd.experiments.sweeps.progress import process_progress
print(f"as of {time.strftime('%Y-%m-%d %H:%M %Z')} (each process's last checkpoint)")
print("process | members | env steps per member | of the budget | wall time | left at its pace so far")
for proc in sorted(Path(sys.argv[1], "sweep", "procs").iterdir()):
    cfg = yaml.safe_load((proc / "config.yaml").read_text())
    print(" | ".join([proc.name, str(len(cfg["members"])), *process_progress(proc, int(cfg["steps"]), len(cfg["members"]))]))
PY
    cat "$1/status.txt"
    if compgen -G "$1/sweep/procs/*/metrics.csv" > /dev/null; then
        "$asrd" plot curves "$1/sweep" --out "$1/curves.png"
    fi
}
describe "$out"
for lost in $(printf '%s\n' "${lost_dirs[@]}" | sort -u); do
    describe "$lost" "trainings lost with their checkpoints and trained again from zero: the last snapshot of each, not a result"
done
