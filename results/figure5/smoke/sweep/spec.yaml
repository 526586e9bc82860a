# Figure 5 of the paper (§5.4, H2): normalised histograms of the distance to the subgoal at the end
# of every high-level action (l2 norm of achieved - subgoal) on Platforms, in three equal training
# phases, HAC vs HAC+ASRD (left) and HiTS vs HiTS+ASRD (right).
# The paper does not state the ASRD quantile order of this figure; we use q = 0.5, the order behind
# both Platforms rows of Table 2 (and HiTS's best on Platforms, §5.3). SRD multiplier 1, window 1000.
artefact: figure5
title: "Platforms: distance to the subgoal at the end of high-level actions, by training phase"
paper_ref: "Figure 5"
seeds: [0, 1, 2, 3, 4]
blocks:
  - env: platforms
    algo: [hac, hits]
    quantile: [null, 0.5]
    srd_multiplier: 1
    window: 1000
render:
  kind: histograms
  panels: algo
  compare: quantile
  phases: 3
