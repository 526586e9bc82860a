# Table 1 of the paper (§5.3, H1: robustness of GCHRL training to varying SRD).
# Final average success rate (mean eval success over the last 10 % of training steps), mean ± std
# over seeds, for every env x algorithm x SRD adaptation (fixed SRD or ASRD with quantile order q)
# x SRD multiplier (the authors' SRD scaled by this factor). Window length 1000 throughout.
# 4 envs x 2 algorithms x 4 SRD variants x 5 multipliers x 5 seeds = 800 runs.
#
# `reported` is read from the text of the paper's Table 1; its text extraction mangles
# several algorithm names ("IIITC", "HIIS", "нас", "IIAC", "inte", "mis") and the fixed-SRD marker of
# two UR5Reacher rows ("•", "AIND"); the row order is Drawbridge HAC (-, .1, .25, .5), Drawbridge HiTS,
# Pendulum HAC, Pendulum HiTS, Platforms HAC, Platforms HiTS, UR5Reacher HAC, UR5Reacher HiTS.
# The caption says five seeds; some cells are only consistent with more (Platforms HiTS fixed SRD:
# 85.7 ± 35.0 and 14.3 ± 35.0 are 6/7 and 1/7 successful seeds with the population std).
artefact: table1
title: "Final success rate (%) vs SRD multiplier, fixed SRD and ASRD"
paper_ref: "Table 1"
seeds: [0, 1, 2, 3, 4]
blocks:
  - env: [drawbridge, pendulum, platforms, ur5reacher]
    algo: [hac, hits]
    quantile: [null, 0.1, 0.25, 0.5]
    srd_multiplier: [0.25, 0.5, 1, 2, 4]
    window: 1000
render:
  kind: table
  rows: [env, algo, quantile]
  columns: srd_multiplier
  final_eps_control: true  # beyond the paper: ASRD beside a fixed SRD at its final ε (asrd ablate final-eps)
reported:
  # SRD multiplier:                  0.25          0.5            1             2             4
  - {env: drawbridge, algo: hac, quantile: null, values: ["97.5 ± 1.7", "60.1 ± 30.4", "10.8 ± 6.7", "0.1 ± 0.0", "0.4 ± 1.0"]}
  - {env: drawbridge, algo: hac, quantile: 0.1,  values: ["94.9 ± 7.6", "88.7 ± 18.7", "98.5 ± 1.8", "94.3 ± 9.1", "92.6 ± 8.0"]}
  - {env: drawbridge, algo: hac, quantile: 0.25, values: ["66.9 ± 22.4", "65.8 ± 27.4", "78.2 ± 21.6", "76.6 ± 28.7", "65.4 ± 5.2"]}
  - {env: drawbridge, algo: hac, quantile: 0.5,  values: ["0.7 ± 0.1", "4.5 ± 4.8", "2.4 ± 3.9", "9.9 ± 9.7", "19.9 ± 27.3"]}
  - {env: drawbridge, algo: hits, quantile: null, values: ["99.9 ± 0.0", "100.0 ± 0.0", "99.6 ± 0.7", "99.8 ± 0.1", "100.0 ± 0.0"]}
  - {env: drawbridge, algo: hits, quantile: 0.1,  values: ["99.9 ± 0.1", "99.9 ± 0.1", "99.9 ± 0.1", "99.9 ± 0.1", "87.7 ± 28.7"]}
  - {env: drawbridge, algo: hits, quantile: 0.25, values: ["99.8 ± 0.3", "99.8 ± 0.2", "99.9 ± 0.0", "99.9 ± 0.2", "96.6 ± 6.7"]}
  - {env: drawbridge, algo: hits, quantile: 0.5,  values: ["99.9 ± 0.1", "99.8 ± 0.3", "99.9 ± 0.0", "99.9 ± 0.1", "83.6 ± 32.7"]}
  - {env: pendulum, algo: hac, quantile: null, values: ["47.3 ± 33.3", "73.3 ± 11.5", "66.0 ± 15.0", "77.1 ± 13.6", "64.9 ± 23.9"]}
  - {env: pendulum, algo: hac, quantile: 0.1,  values: ["41.8 ± 30.5", "50.8 ± 36.1", "58.6 ± 27.0", "81.1 ± 15.8", "87.2 ± 4.7"]}
  - {env: pendulum, algo: hac, quantile: 0.25, values: ["34.1 ± 31.4", "51.1 ± 33.8", "80.0 ± 7.1", "85.3 ± 5.6", "84.0 ± 7.5"]}
  - {env: pendulum, algo: hac, quantile: 0.5,  values: ["18.5 ± 21.7", "42.6 ± 36.2", "57.4 ± 27.6", "75.1 ± 8.2", "82.8 ± 5.1"]}
  - {env: pendulum, algo: hits, quantile: null, values: ["81.2 ± 10.9", "91.7 ± 0.4", "90.2 ± 2.0", "84.6 ± 7.9", "70.8 ± 7.3"]}
  - {env: pendulum, algo: hits, quantile: 0.1,  values: ["92.0 ± 4.1", "89.8 ± 6.9", "91.1 ± 3.6", "89.9 ± 2.4", "86.9 ± 5.5"]}
  - {env: pendulum, algo: hits, quantile: 0.25, values: ["91.2 ± 3.2", "75.2 ± 18.5", "89.3 ± 5.7", "86.9 ± 4.2", "83.5 ± 4.6"]}
  - {env: pendulum, algo: hits, quantile: 0.5,  values: ["87.8 ± 1.5", "79.4 ± 7.9", "85.4 ± 8.1", "82.6 ± 3.1", "82.3 ± 5.5"]}
  - {env: platforms, algo: hac, quantile: null, values: ["37.0 ± 36.3", "27.6 ± 17.5", "43.5 ± 29.2", "6.0 ± 8.5", "0.3 ± 0.6"]}
  - {env: platforms, algo: hac, quantile: 0.1,  values: ["54.3 ± 39.7", "2.4 ± 4.6", "4.1 ± 6.8", "4.3 ± 6.5", "14.5 ± 16.4"]}
  - {env: platforms, algo: hac, quantile: 0.25, values: ["49.7 ± 37.3", "37.8 ± 38.0", "45.1 ± 39.9", "44.4 ± 39.3", "35.7 ± 34.1"]}
  - {env: platforms, algo: hac, quantile: 0.5,  values: ["39.6 ± 3.1", "55.9 ± 21.8", "35.1 ± 18.2", "27.4 ± 26.9", "48.0 ± 23.4"]}
  - {env: platforms, algo: hits, quantile: null, values: ["66.8 ± 46.4", "75.8 ± 24.2", "85.7 ± 35.0", "66.7 ± 47.1", "14.3 ± 35.0"]}
  - {env: platforms, algo: hits, quantile: 0.1,  values: ["79.0 ± 25.9", "82.0 ± 19.0", "67.4 ± 34.5", "69.9 ± 29.4", "64.2 ± 35.5"]}
  - {env: platforms, algo: hits, quantile: 0.25, values: ["80.7 ± 31.5", "64.4 ± 43.2", "61.6 ± 41.1", "60.5 ± 41.3", "79.5 ± 33.0"]}
  - {env: platforms, algo: hits, quantile: 0.5,  values: ["86.9 ± 23.4", "82.2 ± 22.7", "75.7 ± 22.8", "57.2 ± 38.2", "93.9 ± 4.6"]}
  - {env: ur5reacher, algo: hac, quantile: null, values: ["99.9 ± 0.0", "99.9 ± 0.1", "99.8 ± 0.1", "99.5 ± 0.7", "90.1 ± 23.8"]}
  - {env: ur5reacher, algo: hac, quantile: 0.1,  values: ["99.8 ± 0.1", "99.9 ± 0.0", "99.7 ± 0.2", "98.9 ± 0.9", "98.7 ± 0.7"]}
  - {env: ur5reacher, algo: hac, quantile: 0.25, values: ["99.9 ± 0.1", "99.9 ± 0.0", "99.8 ± 0.1", "99.5 ± 0.2", "98.8 ± 1.1"]}
  - {env: ur5reacher, algo: hac, quantile: 0.5,  values: ["99.9 ± 0.0", "99.9 ± 0.1", "99.8 ± 0.1", "99.4 ± 0.4", "99.5 ± 0.3"]}
  - {env: ur5reacher, algo: hits, quantile: null, values: ["100.0 ± 0.0", "100.0 ± 0.0", "100.0 ± 0.0", "99.1 ± 1.0", "93.1 ± 3.0"]}
  - {env: ur5reacher, algo: hits, quantile: 0.1,  values: ["100.0 ± 0.0", "100.0 ± 0.0", "100.0 ± 0.0", "100.0 ± 0.0", "100.0 ± 0.0"]}
  - {env: ur5reacher, algo: hits, quantile: 0.25, values: ["100.0 ± 0.0", "100.0 ± 0.0", "100.0 ± 0.0", "100.0 ± 0.0", "100.0 ± 0.0"]}
  - {env: ur5reacher, algo: hits, quantile: 0.5,  values: ["100.0 ± 0.0", "100.0 ± 0.0", "100.0 ± 0.0", "100.0 ± 0.0", "100.0 ± 0.0"]}
budgets:
  # One column of the table at the paper's budget that a 2-core machine affords in under an hour:
  # Drawbridge HAC at SRD multiplier 1 (the paper's headline cell), all four SRD variants, 3 seeds,
  # 12 members in one process.
  drawbridge-hac-m1:
    description: "paper steps; Drawbridge HAC, SRD multiplier 1 only, first 3 seeds"
    steps_scale: 1.0
    seeds: 3
    restrict: {env: [drawbridge], algo: [hac], srd_multiplier: [1]}
    members_per_process: 12
  # The reproduction campaign at the paper's step counts (see results/REPORT.md). Members per
  # process are sized so that one process finishes within a working session of about 3 hours (the
  # campaign's machine keeps no files from one session to the next, so a process that does not
  # finish is lost). Whole Drawbridge HAC runs train faster per core at K = 7 (about 2,100
  # agent-env-steps per CPU second) than at K = 25 (1,450); item 1's first 50 runs ran at K = 25.
  # A run's id does not depend on its process, so regrouping keeps every finished run.
  drawbridge-hac:
    description: "paper steps; Drawbridge HAC, the whole block (every SRD variant and multiplier), 5 seeds"
    steps_scale: 1.0
    restrict: {env: [drawbridge], algo: [hac]}
    members_per_process: 7
  # More seeds for the cells of the headline claim whose 5-seed CI misses the paper's mean (fixed
  # SRD, q = 0.1 and q = 0.25 at multiplier 1): seeds 0-4 are item 1's runs (same run ids), so
  # only seeds 5-9 train. Not a paper budget: the verdicts stay on the paper's 5 seeds.
  drawbridge-hac-m1-10seeds:
    description: "paper steps; Drawbridge HAC, SRD multiplier 1, fixed SRD and q = 0.1, 0.25, seeds 0-9"
    steps_scale: 1.0
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    restrict: {env: [drawbridge], algo: [hac], srd_multiplier: [1], quantile: [null, 0.1, 0.25]}
    members_per_process: 8
  pendulum-m1:
    description: "paper steps; Pendulum HAC and HiTS, SRD multiplier 1 only, 5 seeds"
    steps_scale: 1.0
    restrict: {env: [pendulum], srd_multiplier: [1]}
    members_per_process: 5
  pendulum-hac-m1:
    description: "paper steps; Pendulum HAC, SRD multiplier 1 only, 5 seeds (the HAC half of pendulum-m1: the cells tune-q on Pendulum HAC is checked against)"
    steps_scale: 1.0
    restrict: {env: [pendulum], algo: [hac], srd_multiplier: [1]}
    members_per_process: 5
  drawbridge-hits-m1:
    description: "paper steps; Drawbridge HiTS, SRD multiplier 1 only, 5 seeds"
    steps_scale: 1.0
    restrict: {env: [drawbridge], algo: [hits], srd_multiplier: [1]}
    # 5 (2 from 2026-12-24 19:20 to 22:35, for the processes then started): whole runs on one core beside
    # Platforms took 1,305 CPU s per member in a 5-member process, 1,780 and 1,923 in two 2-member ones
    # (the 3-round benchmark windows had suggested 0.93 of the pace, not 0.7), and a 5-member process
    # took 2.25 h of wall time, within a session
    members_per_process: 5
  platforms-m1:
    description: "paper steps; Platforms HAC and HiTS, SRD multiplier 1, fixed SRD and q = 0.5, first 3 seeds"
    steps_scale: 1.0
    seeds: 3
    restrict: {env: [platforms], srd_multiplier: [1], quantile: [null, 0.5]}
    members_per_process: 2 # as paper/figure5.yaml's budgets of the same runs
  ur5reacher-m1:
    description: "paper steps; UR5Reacher HAC and HiTS, SRD multiplier 1, fixed SRD and q = 0.1 (Figure 4's tolerance x 1 runs), 5 seeds"
    steps_scale: 1.0
    restrict: {env: [ur5reacher], srd_multiplier: [1], quantile: [null, 0.1]}
    members_per_process: 5
  # Issue 32 (the rest of the paper two cores afford), items 5 and 6, at the paper's step counts. A run's id
  # does not depend on its budget: the runs another budget already trained are found, not trained again.
  ur5reacher-m1-all:
    description: "paper steps; UR5Reacher HAC and HiTS, SRD multiplier 1, every SRD variant, 5 seeds"
    steps_scale: 1.0
    restrict: {env: [ur5reacher], srd_multiplier: [1]}
    members_per_process: 5
  # The multiplier columns (0.25, 0.5, 2, 4) beyond Drawbridge HAC: fixed SRD and the quantile of
  # each block's Table 2 row (paper/table2.yaml), the paper's robustness claims for the other blocks.
  multipliers-drawbridge-hits:
    description: "paper steps; Drawbridge HiTS, SRD multipliers 0.25, 0.5, 2, 4, fixed SRD and q = 0.1, 5 seeds"
    steps_scale: 1.0
    restrict: {env: [drawbridge], algo: [hits], srd_multiplier: [0.25, 0.5, 2, 4], quantile: [null, 0.1]}
    members_per_process: 5  # as drawbridge-hits-m1
  multipliers-pendulum-hac:
    description: "paper steps; Pendulum HAC, SRD multipliers 0.25, 0.5, 2, 4, fixed SRD and q = 0.25, 5 seeds"
    steps_scale: 1.0
    restrict: {env: [pendulum], algo: [hac], srd_multiplier: [0.25, 0.5, 2, 4], quantile: [null, 0.25]}
    members_per_process: 5
  multipliers-pendulum-hits:
    description: "paper steps; Pendulum HiTS, SRD multipliers 0.25, 0.5, 2, 4, fixed SRD and q = 0.1, 5 seeds"
    steps_scale: 1.0
    restrict: {env: [pendulum], algo: [hits], srd_multiplier: [0.25, 0.5, 2, 4], quantile: [null, 0.1]}
    members_per_process: 5
  multipliers-ur5reacher-hac:
    description: "paper steps; UR5Reacher HAC, SRD multipliers 0.25, 0.5, 2, 4, fixed SRD and q = 0.5, 5 seeds"
    steps_scale: 1.0
    restrict: {env: [ur5reacher], algo: [hac], srd_multiplier: [0.25, 0.5, 2, 4], quantile: [null, 0.5]}
    members_per_process: 5
  multipliers-ur5reacher-hits:
    description: "paper steps; UR5Reacher HiTS, SRD multipliers 0.25, 0.5, 2, 4, fixed SRD and q = 0.1, 5 seeds"
    steps_scale: 1.0
    restrict: {env: [ur5reacher], algo: [hits], srd_multiplier: [0.25, 0.5, 2, 4], quantile: [null, 0.1]}
    members_per_process: 5
  # Issue 30, item 4: Table 1's Platforms cells at multiplier 1, every SRD variant, 5 seeds (the
  # fixed SRD and q = 0.5 runs are Figure 5's, same ids).
  platforms-m1-all:
    description: "paper steps; Platforms HAC and HiTS, SRD multiplier 1, every SRD variant, 5 seeds"
    steps_scale: 1.0
    restrict: {env: [platforms], srd_multiplier: [1]}
    members_per_process: 2 # as paper/figure5.yaml's budgets
