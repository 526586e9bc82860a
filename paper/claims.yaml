# The paper's claims (§5) and the criteria by which results/REPORT.md judges each one.
# Written and committed before any campaign result at the paper's budget came in; `asrd report`
# applies these rules unchanged. The metric of a run is its final success (mean evaluation success
# over the evaluations in the last 10 % of training steps, in percent) unless a claim names another.
#
# Criteria, fixed in advance:
# - cell: the paper's mean lies inside our 95 % percentile-bootstrap CI of the mean over seeds,
#   widened by `cell_slack` points on each side (evaluations come in steps of 1/10 or 1/20 of an
#   episode batch, so a CI of identical seeds is a single point).
# - claim: a one-sided permutation test over seeds (scipy.stats.permutation_test, exact, statistic
#   = difference of means) in the paper's direction. reproduced: p <= alpha; partly: our difference
#   has the paper's sign but p > alpha; not reproduced: our difference is zero or of the other sign.
#   With 5 seeds a side the smallest p is 1/252; with 3 seeds a side it is 1/20 = 0.05.
#   A `difference` side (a - b) pairs the seeds of a and b by seed number.
#   An `at_least` claim holds when every listed cell's mean is at least `value` (no test).
#   A claim over several training phases (`phases`, thirds of training by env steps) is reproduced
#   when every phase is, not reproduced when no phase has the paper's sign, and partly otherwise.
#   Subgoal-distance metrics are per seed: the mean, std or 90th percentile of the l2 distance
#   between achieved state and subgoal at the end of every high-level action in the phase.
# - hypothesis: reproduced when every claim of it that has results is reproduced; not reproduced
#   when none is reproduced or partly; partly otherwise. Claims without results say "not run".
cell_slack: 1.0
alpha: 0.05
metric_reading: eval   # verdicts use evaluation success; REPORT.md gives training-episode success beside it
# The campaign's items: the compute section of REPORT.md sums CPU time over their runs.
items:
  - {label: "1. Table 1, Drawbridge HAC, whole block", artefact: table1, budget: drawbridge-hac}
  - {label: "1b. Table 1, Drawbridge HAC, multiplier 1, seeds 0-9 (seeds 0-4 are item 1's runs)", artefact: table1, budget: drawbridge-hac-m1-10seeds}
  - {label: "2. Figure 4, UR5Reacher", artefact: figure4, budget: paper}
  - {label: "3. Table 1, Pendulum, multiplier 1", artefact: table1, budget: pendulum-m1}
  - {label: "4. Table 2, Drawbridge HAC windows", artefact: table2, budget: drawbridge-hac}
  - {label: "5. Table 1, Drawbridge HiTS, multiplier 1", artefact: table1, budget: drawbridge-hits-m1}
  - {label: "Platforms: Figure 5 and Table 1's Platforms cells", artefact: figure5, budget: paper-3seeds}
# The cell tables of each hypothesis in REPORT.md (ours beside the paper's numbers).
tables:
  - {hypothesis: H0, artefact: figure4, budget: paper}
  - {hypothesis: H1, artefact: table1, budget: drawbridge-hac}
  - {hypothesis: H1, artefact: table1, budget: drawbridge-hac-m1-10seeds}
  - {hypothesis: H1, artefact: table1, budget: drawbridge-hits-m1}
  - {hypothesis: H1, artefact: table1, budget: pendulum-m1}
  - {hypothesis: H1, artefact: table1, budget: platforms-m1}
  - {hypothesis: H1, artefact: table1, budget: ur5reacher-m1}
  - {hypothesis: H2, artefact: table2, budget: drawbridge-hac}
  - {hypothesis: H2, artefact: figure5, budget: paper-3seeds}
hypotheses:
  H0: "Performance is highly sensitive to the env's goal required distance, and ASRD helps when the goal must be reached more precisely (Figure 4)."
  H1: "ASRD makes training robust to the SRD multiplier; in particular it rescues HAC on Drawbridge at the authors' SRD (Table 1)."
  H2: "ASRD reaches subgoals more precisely as training goes on; the window length influences it (Table 2, Figure 5)."
claims:
  # ---------------------------------------------------------------- H0, Figure 4 (UR5Reacher)
  - id: H0.1
    hypothesis: H0
    text: "More precise goals are harder: fixed-SRD HAC succeeds less at goal tolerance x 0.1 than x 1."
    artefact: figure4
    budget: paper
    larger: {algo: hac, quantile: null, goal_tolerance_scale: 1}
    smaller: {algo: hac, quantile: null, goal_tolerance_scale: 0.1}
  - id: H0.2
    hypothesis: H0
    text: "More precise goals are harder: fixed-SRD HiTS succeeds less at goal tolerance x 0.1 than x 1."
    artefact: figure4
    budget: paper
    larger: {algo: hits, quantile: null, goal_tolerance_scale: 1}
    smaller: {algo: hits, quantile: null, goal_tolerance_scale: 0.1}
  - id: H0.3
    hypothesis: H0
    text: "HAC is more sensitive than HiTS: its loss of success from tolerance x 1 to x 0.1 is larger (fixed SRD)."
    artefact: figure4
    budget: paper
    larger: {difference: [{algo: hac, quantile: null, goal_tolerance_scale: 1}, {algo: hac, quantile: null, goal_tolerance_scale: 0.1}]}
    smaller: {difference: [{algo: hits, quantile: null, goal_tolerance_scale: 1}, {algo: hits, quantile: null, goal_tolerance_scale: 0.1}]}
  - id: H0.4
    hypothesis: H0
    text: "ASRD (q = 0.1) helps HAC when the goal is 4x more precise (tolerance x 0.25)."
    artefact: figure4
    budget: paper
    larger: {algo: hac, quantile: 0.1, goal_tolerance_scale: 0.25}
    smaller: {algo: hac, quantile: null, goal_tolerance_scale: 0.25}
  - id: H0.5
    hypothesis: H0
    text: "ASRD (q = 0.1) helps HAC when the goal is 10x more precise (tolerance x 0.1)."
    artefact: figure4
    budget: paper
    larger: {algo: hac, quantile: 0.1, goal_tolerance_scale: 0.1}
    smaller: {algo: hac, quantile: null, goal_tolerance_scale: 0.1}
  - id: H0.6
    hypothesis: H0
    text: "ASRD (q = 0.1) helps HiTS when the goal is 4x more precise (tolerance x 0.25)."
    artefact: figure4
    budget: paper
    larger: {algo: hits, quantile: 0.1, goal_tolerance_scale: 0.25}
    smaller: {algo: hits, quantile: null, goal_tolerance_scale: 0.25}
  - id: H0.7
    hypothesis: H0
    text: "ASRD (q = 0.1) helps HiTS when the goal is 10x more precise (tolerance x 0.1)."
    artefact: figure4
    budget: paper
    larger: {algo: hits, quantile: 0.1, goal_tolerance_scale: 0.1}
    smaller: {algo: hits, quantile: null, goal_tolerance_scale: 0.1}
  # ---------------------------------------------------------------- H1, Table 1
  - id: H1.1
    hypothesis: H1
    text: "ASRD (q = 0.1) rescues HAC on Drawbridge at the authors' SRD (10.8 % -> 98.5 %)."
    artefact: table1
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 1}
    smaller: {env: drawbridge, algo: hac, quantile: null, srd_multiplier: 1}
  - id: H1.2
    hypothesis: H1
    text: "Fixed-SRD HAC on Drawbridge collapses as the SRD grows (97.5 % at multiplier 0.25, 0.4 % at 4)."
    artefact: table1
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, quantile: null, srd_multiplier: 0.25}
    smaller: {env: drawbridge, algo: hac, quantile: null, srd_multiplier: 4}
  - id: H1.3
    hypothesis: H1
    text: "HAC + ASRD (q = 0.1) on Drawbridge is robust to the multiplier: at least 80 % at every multiplier (paper 88.7-98.5 %)."
    artefact: table1
    budget: drawbridge-hac
    at_least:
      value: 80
      cells:
        - {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 0.25}
        - {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 0.5}
        - {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 1}
        - {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 2}
        - {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 4}
  - id: H1.4
    hypothesis: H1
    text: "HAC + ASRD (q = 0.1) beats fixed SRD on Drawbridge at multiplier 2 (94.3 % vs 0.1 %)."
    artefact: table1
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 2}
    smaller: {env: drawbridge, algo: hac, quantile: null, srd_multiplier: 2}
  - id: H1.5
    hypothesis: H1
    text: "HAC + ASRD (q = 0.1) beats fixed SRD on Drawbridge at multiplier 4 (92.6 % vs 0.4 %)."
    artefact: table1
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 4}
    smaller: {env: drawbridge, algo: hac, quantile: null, srd_multiplier: 4}
  - id: H1.6
    hypothesis: H1
    text: "HAC + ASRD (q = 0.25) beats fixed SRD on Drawbridge at the authors' SRD (78.2 % vs 10.8 %)."
    artefact: table1
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, quantile: 0.25, srd_multiplier: 1}
    smaller: {env: drawbridge, algo: hac, quantile: null, srd_multiplier: 1}
  - id: H1.7
    hypothesis: H1
    text: "At multiplier 1 ASRD boosts Pendulum HAC (q = 0.25: 80.0 % vs 66.0 %)."
    artefact: table1
    budget: pendulum-m1
    larger: {env: pendulum, algo: hac, quantile: 0.25, srd_multiplier: 1}
    smaller: {env: pendulum, algo: hac, quantile: null, srd_multiplier: 1}
  - id: H1.8
    hypothesis: H1
    text: "At multiplier 1 ASRD boosts Pendulum HiTS (q = 0.1: 91.1 % vs 90.2 %)."
    artefact: table1
    budget: pendulum-m1
    larger: {env: pendulum, algo: hits, quantile: 0.1, srd_multiplier: 1}
    smaller: {env: pendulum, algo: hits, quantile: null, srd_multiplier: 1}
  - id: H1.9
    hypothesis: H1
    text: "At multiplier 1 ASRD boosts Drawbridge HiTS (q = 0.1: 99.9 % vs 99.6 %)."
    artefact: table1
    budget: drawbridge-hits-m1
    larger: {env: drawbridge, algo: hits, quantile: 0.1, srd_multiplier: 1}
    smaller: {env: drawbridge, algo: hits, quantile: null, srd_multiplier: 1}
  - id: H1.10
    hypothesis: H1
    text: "At multiplier 1 ASRD does not help HiTS on Platforms (q = 0.5: 75.7 % vs fixed 85.7 %): fixed SRD is higher."
    artefact: table1
    budget: platforms-m1
    larger: {env: platforms, algo: hits, quantile: null, srd_multiplier: 1}
    smaller: {env: platforms, algo: hits, quantile: 0.5, srd_multiplier: 1}
  # ---------------------------------------------------------------- H2, Figure 5 (Platforms) and Table 2
  - id: H2.1
    hypothesis: H2
    text: "HAC + ASRD ends its high-level actions closer to the subgoal than HAC (smaller mean distance), in every training phase."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_mean
    phases: [1, 2, 3]
    larger: {algo: hac, quantile: null}
    smaller: {algo: hac, quantile: 0.5}
  - id: H2.2
    hypothesis: H2
    text: "HiTS + ASRD ends its high-level actions closer to the subgoal than HiTS (smaller mean distance), in every training phase."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_mean
    phases: [1, 2, 3]
    larger: {algo: hits, quantile: null}
    smaller: {algo: hits, quantile: 0.5}
  - id: H2.3
    hypothesis: H2
    text: "ASRD's distances to the subgoal have a smaller variance than fixed SRD's (HAC), in every phase."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_std
    phases: [1, 2, 3]
    larger: {algo: hac, quantile: null}
    smaller: {algo: hac, quantile: 0.5}
  - id: H2.4
    hypothesis: H2
    text: "ASRD's distances to the subgoal have a smaller variance than fixed SRD's (HiTS), in every phase."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_std
    phases: [1, 2, 3]
    larger: {algo: hits, quantile: null}
    smaller: {algo: hits, quantile: 0.5}
  - id: H2.5
    hypothesis: H2
    text: "HiTS + ASRD's distance distribution has a thinner tail than HiTS's late in training (90th percentile, last phase)."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_p90
    phases: [3]
    larger: {algo: hits, quantile: null}
    smaller: {algo: hits, quantile: 0.5}
  - id: H2.6
    hypothesis: H2
    text: "Subgoals get more reachable as training goes on: HiTS + ASRD's mean distance is smaller in the last phase than in the first."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_mean
    larger: {algo: hits, quantile: 0.5, phase: 1}
    smaller: {algo: hits, quantile: 0.5, phase: 3}
  - id: H2.7
    hypothesis: H2
    text: "Subgoals get more reachable as training goes on: HAC + ASRD's mean distance is smaller in the last phase than in the first."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_mean
    larger: {algo: hac, quantile: 0.5, phase: 1}
    smaller: {algo: hac, quantile: 0.5, phase: 3}
  - id: H2.8
    hypothesis: H2
    text: "On Drawbridge, HAC + ASRD (q = 0.1) with window 1000 beats window 50 (98.5 % vs 88.9 %)."
    artefact: table2
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, window: 1000}
    smaller: {env: drawbridge, algo: hac, window: 50}
  - id: H2.9
    hypothesis: H2
    text: "On Drawbridge, HAC + ASRD (q = 0.1) with window 1000 beats window 500 (98.5 % vs 87.7 %)."
    artefact: table2
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, window: 1000}
    smaller: {env: drawbridge, algo: hac, window: 500}
