# Figure 4 of the paper (§5.2, H0): sensitivity to the env goal required distance on UR5Reacher.
# Success rate vs env steps for HAC and HiTS, with fixed SRD and with ASRD, with the env goal
# tolerance scaled by 1, 0.25 and 0.1 ("increased the necessary precision by 4 and 10 times").
# The paper does not state the ASRD quantile order of this figure; we use q = 0.1 for both algorithms
# (on UR5Reacher every q gives the same Table-1 result at multiplier 1, within 0.1 points).
# SRD multiplier 1 and window 1000 as in the undisturbed Table-1 setting.
artefact: figure4
title: "UR5Reacher: success rate vs env steps for goal tolerance scale 1, 0.25, 0.1"
paper_ref: "Figure 4"
seeds: [0, 1, 2, 3, 4]
blocks:
  - env: ur5reacher
    algo: [hac, hits]
    quantile: [null, 0.1]
    srd_multiplier: 1
    window: 1000
    goal_tolerance_scale: [1, 0.25, 0.1]
render:
  kind: curves
  panels: algo
  lines: [quantile, goal_tolerance_scale]
budgets:
  paper:
    members_per_process: 5   # UR5Reacher trains fastest per core at K = 5 (results/benchmarks/throughput.md)
