# Issue 33: why ASRD helps in the paper and not here. Three readings of the paper, and (added on
# 2026-12-24) one choice where the original code departs from the HAC paper, each trained on the
# cells where our ASRD falls short of the paper's (results/REPORT.md):
#   G1  UR5Reacher HAC at goal tolerance x 0.1: ASRD q = 0.1 ends at 0.0 % (every seed collapses),
#       fixed SRD at 50.2 %, the paper's Figure 4 a gain of ASRD over fixed SRD;
#   G2  Drawbridge HAC, SRD multiplier 1, q = 0.1: ours 81.2 % on ten seeds, the paper's 98.5 +- 1.8.
# The budgets below are the hypotheses; paper/asrd_gap_criteria.yaml fixes, before any of these
# runs, what each must show to count as explaining a gap. Every run is at the paper's step counts,
# window 1000 and multiplier 1. The cells they are compared with (per-dimension ASRD q = 0.1 and
# fixed SRD) are committed already, in results/figure4/paper and results/table1/drawbridge-hac.
artefact: asrd_gap
title: "Why ASRD helps in the paper and not here: the quantile of Figure 4, a joint ASRD, deterministic subgoal tests, terminal penalties"
paper_ref: "Figure 4, Table 1 (Drawbridge HAC), Algorithm 1, §4"
seeds: [0, 1, 2, 3, 4]
blocks:
  - {env: ur5reacher, algo: hac, quantile: [null, 0.1, 0.25, 0.5], srd_multiplier: 1, window: 1000, goal_tolerance_scale: [0.1, 0.25]}
  - {env: drawbridge, algo: hac, quantile: [null, 0.1], srd_multiplier: 1, window: 1000}
render:
  kind: table
  rows: [env, algo, quantile]
  columns: goal_tolerance_scale
budgets:
  # 1. Which q Figure 4 used: the paper does not say; figure4.yaml chose q = 0.1 (its runs are the
  #    q = 0.1 cells here, same ids). Does the collapse at x 0.1 depend on q?
  q-order:
    description: "paper steps; UR5Reacher HAC ASRD q = 0.25 and 0.5 at goal tolerance x 0.1 and x 0.25, 5 seeds"
    steps_scale: 1.0
    restrict: {env: [ur5reacher], quantile: [0.25, 0.5]}
    members_per_process: 5
  # 2. A joint fraction (§4: the SRD "is designated online for a given fraction of recent final
  #    episode states to have got close enough to their goals") instead of Algorithm 1's quantile per
  #    dimension: srd_rule joint (asrd/srd.py).
  joint:
    description: "paper steps; srd_rule joint, q = 0.1: UR5Reacher HAC at x 0.1 and Drawbridge HAC at multiplier 1, 5 seeds"
    steps_scale: 1.0
    overrides: {srd_rule: joint}
    restrict: {quantile: [0.1], goal_tolerance_scale: [0.1, 1]}
    members_per_process: 5
  # 3. Subgoal tests with "the deterministic LL policy" (the paper) instead of the original code's
  #    stochastic lower level (our default).
  deterministic-tests:
    description: "paper steps; deterministic subgoal tests, q = 0.1: UR5Reacher HAC at x 0.1 and Drawbridge HAC at multiplier 1, 5 seeds"
    steps_scale: 1.0
    overrides: {deterministic_subgoal_tests: true}
    restrict: {quantile: [0.1], goal_tolerance_scale: [0.1, 1]}
    members_per_process: 5
  # Beside hypothesis 3, not judged (added on 2026-12-24, after its verdicts came in): G2's
  # per-dimension cell has ten seeds (table1 drawbridge-hac-m1-10seeds) and its seeds 5-9 all end
  # at 100 %, so deterministic tests on seeds 5-9 too, to set them against all ten. Seeds 0-4 are
  # the deterministic-tests runs (same ids).
  deterministic-tests-10seeds:
    description: "paper steps; deterministic subgoal tests, q = 0.1: Drawbridge HAC at multiplier 1, seeds 0-9"
    steps_scale: 1.0
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    overrides: {deterministic_subgoal_tests: true}
    restrict: {env: [drawbridge], quantile: [0.1]}
    members_per_process: 5
  # 4. Added on 2026-12-24 with its criteria, before its runs: not a reading of the ASRD paper but the HAC
  #    paper's gamma = 0 for penalty transitions (bootstrap_testing_transitions false; the original code
  #    bootstraps them). Fixed SRD with the same option beside, not judged.
  terminal-penalties:
    description: "paper steps; penalty transitions not bootstrapped, fixed SRD and q = 0.1: UR5Reacher HAC at x 0.1 and Drawbridge HAC at multiplier 1, 5 seeds"
    steps_scale: 1.0
    overrides: {bootstrap_testing_transitions: false}
    restrict: {quantile: [null, 0.1], goal_tolerance_scale: [0.1, 1]}
    members_per_process: 5
