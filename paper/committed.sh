# Sourced by the campaign scripts (paper/campaign.sh, paper/beyond.sh, benchmarks/external_campaign.sh):
# copy committed finished runs into a campaign folder that lacks them. A finished run needs no
# checkpoint, so a campaign whose folder was lost (a machine that did not keep its files) trains
# only what is missing when it is run again.

seed_dir() {  # seed_dir COMMITTED OUT [MARKER]: copy COMMITTED to OUT if OUT is missing and COMMITTED/MARKER (default DONE) exists
    if [ ! -e "$2" ] && [ -e "$1/${3:-DONE}" ]; then
        mkdir -p "$(dirname "$2")" && cp -r "$1" "$2"
    fi
}

seed_sweep() {  # seed_sweep COMMITTED_SWEEP OUT_SWEEP: every finished process folder missing there
    # A process with a stopped member is not copied: its stop is avoidable (σ is computed without
    # overflow since 2026-12-22, results/REPORT.md), so the campaign trains it again; members that
    # did not stop train to the same bits (tests/test_fingerprint.py).
    local proc
    for proc in "$1"/procs/*/; do
        [ -d "$proc" ] || continue
        grep -q '"status": "stopped"' "$proc/summary.json" 2>/dev/null && continue
        seed_dir "${proc%/}" "$2/procs/$(basename "$proc")"
    done
    return 0
}
