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
budgets:
  # The Platforms runs at the paper's step counts; the same runs (same ids) are Table 1's
  # platforms-m1 cells. HiTS is trained first, then HAC, two members per process: a 6-member
  # process needs a day of one core here, longer than the campaign's machine has been kept for
  # sure (it lost every checkpoint three times), while a 2-member process needs about 7 h (HiTS) to
  # 13 h (HAC, est.). The 3-round benchmarks put a small cost per member on it
  # (results/benchmarks/members_per_process.md and three repeats, beside the other campaign, means
  # of aggregate agent-env-steps/s: Platforms HiTS 354 at 2 members against 430 at 6, HAC 225
  # against 246); whole runs have not shown it: the first 2-member HiTS process reached 2 M env steps per
  # member in 2.7 h of wall time, the lost 6-member one in 10.0 h (1.49 M against 1.20 M
  # member-steps per hour; the 2-member one in less busy sessions), and all 5 M in 6.4 h
  # (20,156 CPU s, platforms-hits-94e42e3d0c). With the machine lost at 2 of the last 10
  # session boundaries, fewer sessions per process more than make up for any such cost. How runs
  # are grouped into processes changes no run's results (run ids and records are the same).
  paper-3seeds:
    description: "paper steps; first 3 seeds"
    steps_scale: 1.0
    seeds: 3
    members_per_process: 2
  hits-3seeds:
    description: "paper steps; HiTS only, first 3 seeds"
    steps_scale: 1.0
    seeds: 3
    restrict: {algo: [hits]}
    members_per_process: 2
  hac-3seeds:
    description: "paper steps; HAC only, first 3 seeds"
    steps_scale: 1.0
    seeds: 3
    restrict: {algo: [hac]}
    members_per_process: 2
  # Issue 30, item 3: the paper's five seeds (seeds 0-2 are the 3-seed budgets' runs, same ids).
  paper-5seeds:
    description: "paper steps; both algorithms, 5 seeds"
    steps_scale: 1.0
    members_per_process: 2
