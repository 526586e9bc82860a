# The paper's claims (§5-§7) and the criteria by which results/REPORT.md judges each one.
# First version: committed before any campaign result at the paper's budget came in. Amended once,
# on 2026-12-23 (issue 31), before the commit whose code computes the new verdicts; the first
# version stays in this file's git history. `asrd report` applies these rules unchanged. The metric
# of a run is its final success (mean evaluation success over the evaluations in the last 10 % of
# training steps, in percent) unless a claim names another. Stds are population stds (ddof = 0),
# the paper's convention.
#
# Criteria, fixed in advance:
# - source: every claim names one. `quote`: a sentence of the paper, verbatim, that states it (a
#   *paper claim*). `table`: a comparison of two cells read from the paper's table (a *cell
#   comparison*). Hypothesis verdicts rest on paper claims only; cell comparisons are judged by the
#   same rule and shown beside them.
# - cell: the paper's mean lies inside our 95 % percentile-bootstrap CI of the mean over seeds,
#   widened by `cell_slack` points on each side (evaluations come in steps of 1/10 or 1/20 of an
#   episode batch, so a CI of identical seeds is a single point).
# - claim: a one-sided permutation test over seeds (scipy.stats.permutation_test, exact, statistic
#   = difference of means) in the paper's direction. reproduced: p <= alpha and our difference has
#   the paper's sign; partly: the paper's sign, p > alpha, and a difference of at least
#   `negligible` (percent metrics: `negligible.points` points; other metrics: `negligible.relative`
#   of the larger side's mean); negligible: the paper's sign, p > alpha, and a smaller difference;
#   not reproduced: our difference is zero or of the other sign. In the combinations below,
#   negligible counts as partly. Beside p, REPORT.md shows our difference with its 95 %
#   percentile-bootstrap CI (each side resampled on its own, 10 000 resamples, fixed random state).
#   With 5 seeds a side the smallest p is 1/252; with 3 seeds a side it is 1/20 = 0.05.
# - sides: a cell; `difference: [a, b]` (a - b, seeds paired by seed number); `range: [cells]`
#   (per seed, the largest minus the smallest of the cells' values, over the seeds all of them
#   have); `mean_of: [cells]` (per seed, the mean of the cells' values, the same seeds).
# - parts: a claim over several training phases (`phases`, thirds of training by env steps) or over
#   several settings (`each`: a list of axis values applied to every cell of both sides) is tested
#   once per part; it is reproduced when every part is, not reproduced when no part has the paper's
#   sign, and partly otherwise; it is not run until every part has results.
# - An `at_least` claim is reproduced when every listed cell's mean is at least `value`, not
#   reproduced when none is, and partly otherwise (no test).
# - Subgoal-distance metrics are per seed: the mean, std or 90th percentile of the l2 distance
#   between achieved state and subgoal at the end of every high-level action in the phase.
# - steps_to_final: per seed, the env steps at the first evaluation from which the mean evaluation
#   success of that evaluation and the next four (fewer at the end of training) is at least 90 % of
#   the seed's final success; a seed whose final success is below 10 % did not converge and counts
#   as its whole training (its env steps). Smaller is faster.
# - hypothesis: over its paper claims with results: reproduced when every one is reproduced; not
#   reproduced when none is reproduced or partly; partly otherwise. Claims without results say
#   "not run".
#
# The amendment of 2026-12-23, and why (issue 31):
# - Every claim names its source. The hypotheses are the paper's own three sentences (§5); the
#   first version paraphrased them and folded Figure 4's ASRD claims into H0's text.
# - H2.8 and H2.9 (window 1000 beats 50 and 500 for HAC on Drawbridge) are cell comparisons now: they
#   read Table 2's numbers, and the text says the opposite ("there is no clear relation between
#   window length and performance for HAC"). H1.2-H1.6 are cell comparisons too: they read Table 1's
#   cells, and the sentences about them ("significantly boosts performance in most cases") name no
#   cell and no count.
# - H1.9 compares q = 0.25, not q = 0.1, by the rule of the multiplier-1 claims below (its cells
#   had no results when this was changed).
# - New paper claims, every comparative sentence of §5.2-§7 that names cells we can train: the
#   4x-precision half of H0's sensitivity sentence (H0.8-H0.10); convergence at precise goals and
#   at the env's own precision (H0.11-H0.16) and for HiTS (H1.18-H1.21); the multiplier-1 boost for
#   UR5Reacher and Platforms HAC (H1.11-H1.13); the best quantile orders (H1.14, H1.15, H1.22-H1.27);
#   Platforms HAC's consistent gain (H1.16, H1.17); window length (H2.10-H2.17).
#   The multiplier-1 boost claims compare the quantile of the paper's highest Table 1 cell at
#   multiplier 1 for that env and algorithm; ties go to the quantile §5.3 names best, else q = 0.1.
# - partly is split: negligible names a difference of the paper's sign that is below `negligible`.
#   The rules of at_least claims and of parts are now stated as REPORT.md applied them.
# - Sentences not tested, for want of a threshold the paper does not give: "same or higher for
#   almost all ... combinations", "significantly boosts performance in most cases", "HAC achieves
#   a low average success rate on the Platforms environment regardless of SRD", "HiTS and HAC
#   exhibit the highest variance in results in the Platforms environment", "there is no clear
#   relation between window length and performance for HAC" (a claim of no effect), "only
#   slightly" (H0.15-H0.16 test the delay's sign only).
# - Some cells of the new claims had committed results when they were written (REPORT.md showed
#   their means); the claims are the paper's sentences, chosen by the rule above, not by them.
cell_slack: 1.0
alpha: 0.05
negligible: {points: 1.0, relative: 0.01}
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
  # added 2026-12-24 (bookkeeping only, no claim or criterion changed): the campaign's later items
  - {label: "Issue 33, joint-fraction ASRD", artefact: asrd_gap, budget: joint}
  - {label: "Issue 33, deterministic subgoal tests", artefact: asrd_gap, budget: deterministic-tests}
  - {label: "Issue 33, deterministic subgoal tests on Drawbridge HAC, seeds 0-9 (seeds 0-4 are the line above's runs; beside the verdicts, not judged)", artefact: asrd_gap, budget: deterministic-tests-10seeds}
  - {label: "Issue 33, Figure 4's q", artefact: asrd_gap, budget: q-order}
  - {label: "Issue 33, penalty transitions not bootstrapped (the HAC paper's gamma = 0)", artefact: asrd_gap, budget: terminal-penalties}
  - {label: "Table 2, HiTS windows 50 / 500", artefact: table2, budget: hits}
  - {label: "Table 2, HAC windows 50 / 500 on Pendulum and UR5Reacher", artefact: table2, budget: hac-pendulum-ur5reacher}
  - {label: "Table 1, UR5Reacher, multiplier 1, every SRD variant", artefact: table1, budget: ur5reacher-m1-all}
  # added 2026-12-24 (bookkeeping only, no claim or criterion changed): the rest of both campaigns
  # (paper/campaign.sh's multiplier columns, paper/platforms.sh's items 3 and 4), for their CPU hours left
  - {label: "Table 1, Drawbridge HiTS, multipliers 0.25, 0.5, 2, 4", artefact: table1, budget: multipliers-drawbridge-hits}
  - {label: "Table 1, Pendulum HiTS, multipliers 0.25, 0.5, 2, 4", artefact: table1, budget: multipliers-pendulum-hits}
  - {label: "Table 1, Pendulum HAC, multipliers 0.25, 0.5, 2, 4", artefact: table1, budget: multipliers-pendulum-hac}
  - {label: "Table 1, UR5Reacher HiTS, multipliers 0.25, 0.5, 2, 4", artefact: table1, budget: multipliers-ur5reacher-hits}
  - {label: "Table 1, UR5Reacher HAC, multipliers 0.25, 0.5, 2, 4", artefact: table1, budget: multipliers-ur5reacher-hac}
  - {label: "Platforms, Figure 5 with the paper's five seeds (seeds 0-2 are the Platforms item's runs above)", artefact: figure5, budget: paper-5seeds}
  - {label: "Platforms, Table 1's cells at multiplier 1, every SRD variant (fixed SRD and q = 0.5 are the line above's runs)", artefact: table1, budget: platforms-m1-all}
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
  # added 2026-12-25 (display only, no claim or criterion changed): issue 32's Table 2 items
  - {hypothesis: H2, artefact: table2, budget: hits}
  - {hypothesis: H2, artefact: table2, budget: hac-pendulum-ur5reacher}
  - {hypothesis: H2, artefact: figure5, budget: paper-3seeds}
hypotheses:
  # The paper's own three hypotheses (§5), verbatim (amended 2026-12-23; see above).
  H0: "performance of HRL methods is highly sensitive to environment goal required distance."
  H1: "the proposed method of varying SRD aids the robustness of the training process of GCHRL with sparse rewards."
  H2: "adjustable SRD allows obtaining higher control precision faster."
claims:
  # ---------------------------------------------------------------- H0, Figure 4 (UR5Reacher)
  - id: H0.1
    source: {quote: "In our observations, we found that when we increased the necessary precision by 4 and 10 times, both algorithms were affected, but HAC showed a greater sensitivity."}
    hypothesis: H0
    text: "More precise goals are harder: fixed-SRD HAC succeeds less at goal tolerance x 0.1 than x 1."
    artefact: figure4
    budget: paper
    larger: {algo: hac, quantile: null, goal_tolerance_scale: 1}
    smaller: {algo: hac, quantile: null, goal_tolerance_scale: 0.1}
  - id: H0.2
    source: {quote: "In our observations, we found that when we increased the necessary precision by 4 and 10 times, both algorithms were affected, but HAC showed a greater sensitivity."}
    hypothesis: H0
    text: "More precise goals are harder: fixed-SRD HiTS succeeds less at goal tolerance x 0.1 than x 1."
    artefact: figure4
    budget: paper
    larger: {algo: hits, quantile: null, goal_tolerance_scale: 1}
    smaller: {algo: hits, quantile: null, goal_tolerance_scale: 0.1}
  - id: H0.3
    source: {quote: "In our observations, we found that when we increased the necessary precision by 4 and 10 times, both algorithms were affected, but HAC showed a greater sensitivity."}
    hypothesis: H0
    text: "HAC is more sensitive than HiTS: its loss of success from tolerance x 1 to x 0.1 is larger (fixed SRD)."
    artefact: figure4
    budget: paper
    larger: {difference: [{algo: hac, quantile: null, goal_tolerance_scale: 1}, {algo: hac, quantile: null, goal_tolerance_scale: 0.1}]}
    smaller: {difference: [{algo: hits, quantile: null, goal_tolerance_scale: 1}, {algo: hits, quantile: null, goal_tolerance_scale: 0.1}]}
  - id: H0.4
    source: {quote: "Notably, our method only slightly delayed convergence in scenarios where environmental precision remained unaltered, but it enhanced performance in cases with disturbances."}
    hypothesis: H0
    text: "ASRD (q = 0.1) helps HAC when the goal is 4x more precise (tolerance x 0.25)."
    artefact: figure4
    budget: paper
    larger: {algo: hac, quantile: 0.1, goal_tolerance_scale: 0.25}
    smaller: {algo: hac, quantile: null, goal_tolerance_scale: 0.25}
  - id: H0.5
    source: {quote: "Notably, our method only slightly delayed convergence in scenarios where environmental precision remained unaltered, but it enhanced performance in cases with disturbances."}
    hypothesis: H0
    text: "ASRD (q = 0.1) helps HAC when the goal is 10x more precise (tolerance x 0.1)."
    artefact: figure4
    budget: paper
    larger: {algo: hac, quantile: 0.1, goal_tolerance_scale: 0.1}
    smaller: {algo: hac, quantile: null, goal_tolerance_scale: 0.1}
  - id: H0.6
    source: {quote: "Notably, our method only slightly delayed convergence in scenarios where environmental precision remained unaltered, but it enhanced performance in cases with disturbances."}
    hypothesis: H0
    text: "ASRD (q = 0.1) helps HiTS when the goal is 4x more precise (tolerance x 0.25)."
    artefact: figure4
    budget: paper
    larger: {algo: hits, quantile: 0.1, goal_tolerance_scale: 0.25}
    smaller: {algo: hits, quantile: null, goal_tolerance_scale: 0.25}
  - id: H0.7
    source: {quote: "Notably, our method only slightly delayed convergence in scenarios where environmental precision remained unaltered, but it enhanced performance in cases with disturbances."}
    hypothesis: H0
    text: "ASRD (q = 0.1) helps HiTS when the goal is 10x more precise (tolerance x 0.1)."
    artefact: figure4
    budget: paper
    larger: {algo: hits, quantile: 0.1, goal_tolerance_scale: 0.1}
    smaller: {algo: hits, quantile: null, goal_tolerance_scale: 0.1}
  # ---- amended 2026-12-23: the 4x-precision half of the sensitivity sentence, and convergence (Figure 4)
  - id: H0.8
    source: {quote: "In our observations, we found that when we increased the necessary precision by 4 and 10 times, both algorithms were affected, but HAC showed a greater sensitivity."}
    hypothesis: H0
    text: "More precise goals are harder: fixed-SRD HAC succeeds less at goal tolerance x 0.25 than x 1."
    artefact: figure4
    budget: paper
    larger: {algo: hac, quantile: null, goal_tolerance_scale: 1}
    smaller: {algo: hac, quantile: null, goal_tolerance_scale: 0.25}
  - id: H0.9
    source: {quote: "In our observations, we found that when we increased the necessary precision by 4 and 10 times, both algorithms were affected, but HAC showed a greater sensitivity."}
    hypothesis: H0
    text: "More precise goals are harder: fixed-SRD HiTS succeeds less at goal tolerance x 0.25 than x 1."
    artefact: figure4
    budget: paper
    larger: {algo: hits, quantile: null, goal_tolerance_scale: 1}
    smaller: {algo: hits, quantile: null, goal_tolerance_scale: 0.25}
  - id: H0.10
    source: {quote: "In our observations, we found that when we increased the necessary precision by 4 and 10 times, both algorithms were affected, but HAC showed a greater sensitivity."}
    hypothesis: H0
    text: "HAC is more sensitive than HiTS: its loss of success from tolerance x 1 to x 0.25 is larger (fixed SRD)."
    artefact: figure4
    budget: paper
    larger: {difference: [{algo: hac, quantile: null, goal_tolerance_scale: 1}, {algo: hac, quantile: null, goal_tolerance_scale: 0.25}]}
    smaller: {difference: [{algo: hits, quantile: null, goal_tolerance_scale: 1}, {algo: hits, quantile: null, goal_tolerance_scale: 0.25}]}
  - id: H0.11
    source: {quote: "Furthermore, when comparing vanilla HAC and HiTS to cases where the ASRD mechanism was used, we noticed that the former two algorithms took longer to reach their final performance."}
    hypothesis: H0
    text: "At goal tolerance x 0.25, fixed-SRD HAC takes longer than HAC + ASRD (q = 0.1) to reach its final performance."
    artefact: figure4
    budget: paper
    metric: steps_to_final
    larger: {algo: hac, quantile: null, goal_tolerance_scale: 0.25}
    smaller: {algo: hac, quantile: 0.1, goal_tolerance_scale: 0.25}
  - id: H0.12
    source: {quote: "Furthermore, when comparing vanilla HAC and HiTS to cases where the ASRD mechanism was used, we noticed that the former two algorithms took longer to reach their final performance."}
    hypothesis: H0
    text: "At goal tolerance x 0.1, fixed-SRD HAC takes longer than HAC + ASRD (q = 0.1) to reach its final performance."
    artefact: figure4
    budget: paper
    metric: steps_to_final
    larger: {algo: hac, quantile: null, goal_tolerance_scale: 0.1}
    smaller: {algo: hac, quantile: 0.1, goal_tolerance_scale: 0.1}
  - id: H0.13
    source: {quote: "Furthermore, when comparing vanilla HAC and HiTS to cases where the ASRD mechanism was used, we noticed that the former two algorithms took longer to reach their final performance."}
    hypothesis: H0
    text: "At goal tolerance x 0.25, fixed-SRD HiTS takes longer than HiTS + ASRD (q = 0.1) to reach its final performance."
    artefact: figure4
    budget: paper
    metric: steps_to_final
    larger: {algo: hits, quantile: null, goal_tolerance_scale: 0.25}
    smaller: {algo: hits, quantile: 0.1, goal_tolerance_scale: 0.25}
  - id: H0.14
    source: {quote: "Furthermore, when comparing vanilla HAC and HiTS to cases where the ASRD mechanism was used, we noticed that the former two algorithms took longer to reach their final performance."}
    hypothesis: H0
    text: "At goal tolerance x 0.1, fixed-SRD HiTS takes longer than HiTS + ASRD (q = 0.1) to reach its final performance."
    artefact: figure4
    budget: paper
    metric: steps_to_final
    larger: {algo: hits, quantile: null, goal_tolerance_scale: 0.1}
    smaller: {algo: hits, quantile: 0.1, goal_tolerance_scale: 0.1}
  - id: H0.15
    source: {quote: "Notably, our method only slightly delayed convergence in scenarios where environmental precision remained unaltered, but it enhanced performance in cases with disturbances."}
    hypothesis: H0
    text: "At the env's own goal tolerance (x 1), HAC + ASRD (q = 0.1) takes longer than fixed SRD to reach its final performance (the delay's sign; 'slightly' is not tested)."
    artefact: figure4
    budget: paper
    metric: steps_to_final
    larger: {algo: hac, quantile: 0.1, goal_tolerance_scale: 1}
    smaller: {algo: hac, quantile: null, goal_tolerance_scale: 1}
  - id: H0.16
    source: {quote: "Notably, our method only slightly delayed convergence in scenarios where environmental precision remained unaltered, but it enhanced performance in cases with disturbances."}
    hypothesis: H0
    text: "At the env's own goal tolerance (x 1), HiTS + ASRD (q = 0.1) takes longer than fixed SRD to reach its final performance (the delay's sign; 'slightly' is not tested)."
    artefact: figure4
    budget: paper
    metric: steps_to_final
    larger: {algo: hits, quantile: 0.1, goal_tolerance_scale: 1}
    smaller: {algo: hits, quantile: null, goal_tolerance_scale: 1}
  # ---------------------------------------------------------------- H1, Table 1
  - id: H1.1
    source: {quote: "The performance of agents in the undisturbed scenario, i.e. where SRD Multiplier is 1, our method yields a boost in performance for every environment/algorithm combination except for HiTS in the Platforms environment."}
    hypothesis: H1
    text: "ASRD (q = 0.1) rescues HAC on Drawbridge at the authors' SRD (10.8 % -> 98.5 %)."
    artefact: table1
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 1}
    smaller: {env: drawbridge, algo: hac, quantile: null, srd_multiplier: 1}
  - id: H1.2
    source: {table: "Table 1"}
    hypothesis: H1
    text: "Fixed-SRD HAC on Drawbridge collapses as the SRD grows (97.5 % at multiplier 0.25, 0.4 % at 4)."
    artefact: table1
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, quantile: null, srd_multiplier: 0.25}
    smaller: {env: drawbridge, algo: hac, quantile: null, srd_multiplier: 4}
  - id: H1.3
    source: {table: "Table 1"}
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
    source: {table: "Table 1"}
    hypothesis: H1
    text: "HAC + ASRD (q = 0.1) beats fixed SRD on Drawbridge at multiplier 2 (94.3 % vs 0.1 %)."
    artefact: table1
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 2}
    smaller: {env: drawbridge, algo: hac, quantile: null, srd_multiplier: 2}
  - id: H1.5
    source: {table: "Table 1"}
    hypothesis: H1
    text: "HAC + ASRD (q = 0.1) beats fixed SRD on Drawbridge at multiplier 4 (92.6 % vs 0.4 %)."
    artefact: table1
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 4}
    smaller: {env: drawbridge, algo: hac, quantile: null, srd_multiplier: 4}
  - id: H1.6
    source: {table: "Table 1"}
    hypothesis: H1
    text: "HAC + ASRD (q = 0.25) beats fixed SRD on Drawbridge at the authors' SRD (78.2 % vs 10.8 %)."
    artefact: table1
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, quantile: 0.25, srd_multiplier: 1}
    smaller: {env: drawbridge, algo: hac, quantile: null, srd_multiplier: 1}
  - id: H1.7
    source: {quote: "The performance of agents in the undisturbed scenario, i.e. where SRD Multiplier is 1, our method yields a boost in performance for every environment/algorithm combination except for HiTS in the Platforms environment."}
    hypothesis: H1
    text: "At multiplier 1 ASRD boosts Pendulum HAC (q = 0.25: 80.0 % vs 66.0 %)."
    artefact: table1
    budget: pendulum-m1
    larger: {env: pendulum, algo: hac, quantile: 0.25, srd_multiplier: 1}
    smaller: {env: pendulum, algo: hac, quantile: null, srd_multiplier: 1}
  - id: H1.8
    source: {quote: "The performance of agents in the undisturbed scenario, i.e. where SRD Multiplier is 1, our method yields a boost in performance for every environment/algorithm combination except for HiTS in the Platforms environment."}
    hypothesis: H1
    text: "At multiplier 1 ASRD boosts Pendulum HiTS (q = 0.1: 91.1 % vs 90.2 %)."
    artefact: table1
    budget: pendulum-m1
    larger: {env: pendulum, algo: hits, quantile: 0.1, srd_multiplier: 1}
    smaller: {env: pendulum, algo: hits, quantile: null, srd_multiplier: 1}
  - id: H1.9
    source: {quote: "The performance of agents in the undisturbed scenario, i.e. where SRD Multiplier is 1, our method yields a boost in performance for every environment/algorithm combination except for HiTS in the Platforms environment."}
    hypothesis: H1
    text: "At multiplier 1 ASRD boosts Drawbridge HiTS (q = 0.25: 99.9 % vs 99.6 %; amended from q = 0.1, see above)."
    artefact: table1
    budget: drawbridge-hits-m1
    larger: {env: drawbridge, algo: hits, quantile: 0.25, srd_multiplier: 1}
    smaller: {env: drawbridge, algo: hits, quantile: null, srd_multiplier: 1}
  - id: H1.10
    source: {quote: "The performance of agents in the undisturbed scenario, i.e. where SRD Multiplier is 1, our method yields a boost in performance for every environment/algorithm combination except for HiTS in the Platforms environment."}
    hypothesis: H1
    text: "At multiplier 1 ASRD does not help HiTS on Platforms (q = 0.5: 75.7 % vs fixed 85.7 %): fixed SRD is higher."
    artefact: table1
    budget: platforms-m1
    larger: {env: platforms, algo: hits, quantile: null, srd_multiplier: 1}
    smaller: {env: platforms, algo: hits, quantile: 0.5, srd_multiplier: 1}
  # ---- amended 2026-12-23: the rest of the multiplier-1 boost, the best quantile orders, Platforms HAC, HiTS convergence (Table 1)
  - id: H1.11
    source: {quote: "The performance of agents in the undisturbed scenario, i.e. where SRD Multiplier is 1, our method yields a boost in performance for every environment/algorithm combination except for HiTS in the Platforms environment."}
    hypothesis: H1
    text: "At multiplier 1 ASRD boosts UR5Reacher HAC (q = 0.5: 99.8 % vs 99.8 % in the paper's own table)."
    artefact: table1
    budget: ur5reacher-m1-all
    larger: {env: ur5reacher, algo: hac, quantile: 0.5, srd_multiplier: 1}
    smaller: {env: ur5reacher, algo: hac, quantile: null, srd_multiplier: 1}
  - id: H1.12
    source: {quote: "The performance of agents in the undisturbed scenario, i.e. where SRD Multiplier is 1, our method yields a boost in performance for every environment/algorithm combination except for HiTS in the Platforms environment."}
    hypothesis: H1
    text: "At multiplier 1 ASRD boosts UR5Reacher HiTS (q = 0.1: 100.0 % vs 100.0 % in the paper's own table)."
    artefact: table1
    budget: ur5reacher-m1
    larger: {env: ur5reacher, algo: hits, quantile: 0.1, srd_multiplier: 1}
    smaller: {env: ur5reacher, algo: hits, quantile: null, srd_multiplier: 1}
  - id: H1.13
    source: {quote: "The performance of agents in the undisturbed scenario, i.e. where SRD Multiplier is 1, our method yields a boost in performance for every environment/algorithm combination except for HiTS in the Platforms environment."}
    hypothesis: H1
    text: "At multiplier 1 ASRD boosts Platforms HAC (q = 0.25: 45.1 % vs 43.5 % in the paper's own table)."
    artefact: table1
    budget: platforms-m1-all
    larger: {env: platforms, algo: hac, quantile: 0.25, srd_multiplier: 1}
    smaller: {env: platforms, algo: hac, quantile: null, srd_multiplier: 1}
  - id: H1.14
    source: {quote: "For all environments, HAC with SRD adaptation obtains good results when using q = 0.25, although for Drawbridge, it obtains even better results using q = 0.1 and for UR5Reacher using q = 0.5."}
    hypothesis: H1
    text: "Drawbridge HAC + ASRD does better with q = 0.1 than with q = 0.25 (mean over the five multipliers, per seed)."
    artefact: table1
    budget: drawbridge-hac
    larger: {mean_of: [{env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 0.25}, {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 0.5}, {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 1}, {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 2}, {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 4}]}
    smaller: {mean_of: [{env: drawbridge, algo: hac, quantile: 0.25, srd_multiplier: 0.25}, {env: drawbridge, algo: hac, quantile: 0.25, srd_multiplier: 0.5}, {env: drawbridge, algo: hac, quantile: 0.25, srd_multiplier: 1}, {env: drawbridge, algo: hac, quantile: 0.25, srd_multiplier: 2}, {env: drawbridge, algo: hac, quantile: 0.25, srd_multiplier: 4}]}
  - id: H1.15
    source: {quote: "For all environments, HAC with SRD adaptation obtains good results when using q = 0.25, although for Drawbridge, it obtains even better results using q = 0.1 and for UR5Reacher using q = 0.5."}
    hypothesis: H1
    text: "UR5Reacher HAC + ASRD does better with q = 0.5 than with q = 0.25 (mean over the five multipliers, per seed)."
    artefact: table1
    budget: paper
    larger: {mean_of: [{env: ur5reacher, algo: hac, quantile: 0.5, srd_multiplier: 0.25}, {env: ur5reacher, algo: hac, quantile: 0.5, srd_multiplier: 0.5}, {env: ur5reacher, algo: hac, quantile: 0.5, srd_multiplier: 1}, {env: ur5reacher, algo: hac, quantile: 0.5, srd_multiplier: 2}, {env: ur5reacher, algo: hac, quantile: 0.5, srd_multiplier: 4}]}
    smaller: {mean_of: [{env: ur5reacher, algo: hac, quantile: 0.25, srd_multiplier: 0.25}, {env: ur5reacher, algo: hac, quantile: 0.25, srd_multiplier: 0.5}, {env: ur5reacher, algo: hac, quantile: 0.25, srd_multiplier: 1}, {env: ur5reacher, algo: hac, quantile: 0.25, srd_multiplier: 2}, {env: ur5reacher, algo: hac, quantile: 0.25, srd_multiplier: 4}]}
  - id: H1.16
    source: {quote: "However, when using SRD adaptation with q = 0.25 and q = 0.5, it consistently achieves a higher success rate compared to the base algorithm."}
    hypothesis: H1
    text: "Platforms HAC + ASRD (q = 0.25) succeeds more than fixed-SRD HAC at every multiplier."
    artefact: table1
    budget: paper
    each: [{srd_multiplier: 0.25}, {srd_multiplier: 0.5}, {srd_multiplier: 1}, {srd_multiplier: 2}, {srd_multiplier: 4}]
    larger: {env: platforms, algo: hac, quantile: 0.25}
    smaller: {env: platforms, algo: hac, quantile: null}
  - id: H1.17
    source: {quote: "However, when using SRD adaptation with q = 0.25 and q = 0.5, it consistently achieves a higher success rate compared to the base algorithm."}
    hypothesis: H1
    text: "Platforms HAC + ASRD (q = 0.5) succeeds more than fixed-SRD HAC at every multiplier."
    artefact: table1
    budget: paper
    each: [{srd_multiplier: 0.25}, {srd_multiplier: 0.5}, {srd_multiplier: 1}, {srd_multiplier: 2}, {srd_multiplier: 4}]
    larger: {env: platforms, algo: hac, quantile: 0.5}
    smaller: {env: platforms, algo: hac, quantile: null}
  - id: H1.18
    source: {quote: "Overall, adaptive SRD results in faster algorithm convergence to optimal policy in HiTS and a boost in the performance of HAC, which without our method cannot solve the Drawbridge environment."}
    hypothesis: H1
    text: "On Drawbridge at multiplier 1, HiTS + ASRD (q = 0.25) reaches its final performance sooner than fixed-SRD HiTS."
    artefact: table1
    budget: drawbridge-hits-m1
    metric: steps_to_final
    larger: {env: drawbridge, algo: hits, quantile: null, srd_multiplier: 1}
    smaller: {env: drawbridge, algo: hits, quantile: 0.25, srd_multiplier: 1}
  - id: H1.19
    source: {quote: "Overall, adaptive SRD results in faster algorithm convergence to optimal policy in HiTS and a boost in the performance of HAC, which without our method cannot solve the Drawbridge environment."}
    hypothesis: H1
    text: "On Pendulum at multiplier 1, HiTS + ASRD (q = 0.1) reaches its final performance sooner than fixed-SRD HiTS."
    artefact: table1
    budget: pendulum-m1
    metric: steps_to_final
    larger: {env: pendulum, algo: hits, quantile: null, srd_multiplier: 1}
    smaller: {env: pendulum, algo: hits, quantile: 0.1, srd_multiplier: 1}
  - id: H1.20
    source: {quote: "Overall, adaptive SRD results in faster algorithm convergence to optimal policy in HiTS and a boost in the performance of HAC, which without our method cannot solve the Drawbridge environment."}
    hypothesis: H1
    text: "On Platforms at multiplier 1, HiTS + ASRD (q = 0.5) reaches its final performance sooner than fixed-SRD HiTS."
    artefact: table1
    budget: platforms-m1
    metric: steps_to_final
    larger: {env: platforms, algo: hits, quantile: null, srd_multiplier: 1}
    smaller: {env: platforms, algo: hits, quantile: 0.5, srd_multiplier: 1}
  - id: H1.21
    source: {quote: "Overall, adaptive SRD results in faster algorithm convergence to optimal policy in HiTS and a boost in the performance of HAC, which without our method cannot solve the Drawbridge environment."}
    hypothesis: H1
    text: "On UR5Reacher at multiplier 1, HiTS + ASRD (q = 0.1) reaches its final performance sooner than fixed-SRD HiTS."
    artefact: table1
    budget: ur5reacher-m1
    metric: steps_to_final
    larger: {env: ur5reacher, algo: hits, quantile: null, srd_multiplier: 1}
    smaller: {env: ur5reacher, algo: hits, quantile: 0.1, srd_multiplier: 1}
  - id: H1.22
    source: {quote: "The best results on HiTS with SRD adaptation obtains using q = 0.25 for Drawbridge, q = 0.1 for Pendulum, q = 0.5 for Platforms, and any q for UR5Reacher."}
    hypothesis: H1
    text: "Drawbridge HiTS + ASRD does better with q = 0.25 than with q = 0.1 (mean over the five multipliers, per seed)."
    artefact: table1
    budget: paper
    larger: {mean_of: [{env: drawbridge, algo: hits, quantile: 0.25, srd_multiplier: 0.25}, {env: drawbridge, algo: hits, quantile: 0.25, srd_multiplier: 0.5}, {env: drawbridge, algo: hits, quantile: 0.25, srd_multiplier: 1}, {env: drawbridge, algo: hits, quantile: 0.25, srd_multiplier: 2}, {env: drawbridge, algo: hits, quantile: 0.25, srd_multiplier: 4}]}
    smaller: {mean_of: [{env: drawbridge, algo: hits, quantile: 0.1, srd_multiplier: 0.25}, {env: drawbridge, algo: hits, quantile: 0.1, srd_multiplier: 0.5}, {env: drawbridge, algo: hits, quantile: 0.1, srd_multiplier: 1}, {env: drawbridge, algo: hits, quantile: 0.1, srd_multiplier: 2}, {env: drawbridge, algo: hits, quantile: 0.1, srd_multiplier: 4}]}
  - id: H1.23
    source: {quote: "The best results on HiTS with SRD adaptation obtains using q = 0.25 for Drawbridge, q = 0.1 for Pendulum, q = 0.5 for Platforms, and any q for UR5Reacher."}
    hypothesis: H1
    text: "Drawbridge HiTS + ASRD does better with q = 0.25 than with q = 0.5 (mean over the five multipliers, per seed)."
    artefact: table1
    budget: paper
    larger: {mean_of: [{env: drawbridge, algo: hits, quantile: 0.25, srd_multiplier: 0.25}, {env: drawbridge, algo: hits, quantile: 0.25, srd_multiplier: 0.5}, {env: drawbridge, algo: hits, quantile: 0.25, srd_multiplier: 1}, {env: drawbridge, algo: hits, quantile: 0.25, srd_multiplier: 2}, {env: drawbridge, algo: hits, quantile: 0.25, srd_multiplier: 4}]}
    smaller: {mean_of: [{env: drawbridge, algo: hits, quantile: 0.5, srd_multiplier: 0.25}, {env: drawbridge, algo: hits, quantile: 0.5, srd_multiplier: 0.5}, {env: drawbridge, algo: hits, quantile: 0.5, srd_multiplier: 1}, {env: drawbridge, algo: hits, quantile: 0.5, srd_multiplier: 2}, {env: drawbridge, algo: hits, quantile: 0.5, srd_multiplier: 4}]}
  - id: H1.24
    source: {quote: "The best results on HiTS with SRD adaptation obtains using q = 0.25 for Drawbridge, q = 0.1 for Pendulum, q = 0.5 for Platforms, and any q for UR5Reacher."}
    hypothesis: H1
    text: "Pendulum HiTS + ASRD does better with q = 0.1 than with q = 0.25 (mean over the five multipliers, per seed)."
    artefact: table1
    budget: paper
    larger: {mean_of: [{env: pendulum, algo: hits, quantile: 0.1, srd_multiplier: 0.25}, {env: pendulum, algo: hits, quantile: 0.1, srd_multiplier: 0.5}, {env: pendulum, algo: hits, quantile: 0.1, srd_multiplier: 1}, {env: pendulum, algo: hits, quantile: 0.1, srd_multiplier: 2}, {env: pendulum, algo: hits, quantile: 0.1, srd_multiplier: 4}]}
    smaller: {mean_of: [{env: pendulum, algo: hits, quantile: 0.25, srd_multiplier: 0.25}, {env: pendulum, algo: hits, quantile: 0.25, srd_multiplier: 0.5}, {env: pendulum, algo: hits, quantile: 0.25, srd_multiplier: 1}, {env: pendulum, algo: hits, quantile: 0.25, srd_multiplier: 2}, {env: pendulum, algo: hits, quantile: 0.25, srd_multiplier: 4}]}
  - id: H1.25
    source: {quote: "The best results on HiTS with SRD adaptation obtains using q = 0.25 for Drawbridge, q = 0.1 for Pendulum, q = 0.5 for Platforms, and any q for UR5Reacher."}
    hypothesis: H1
    text: "Pendulum HiTS + ASRD does better with q = 0.1 than with q = 0.5 (mean over the five multipliers, per seed)."
    artefact: table1
    budget: paper
    larger: {mean_of: [{env: pendulum, algo: hits, quantile: 0.1, srd_multiplier: 0.25}, {env: pendulum, algo: hits, quantile: 0.1, srd_multiplier: 0.5}, {env: pendulum, algo: hits, quantile: 0.1, srd_multiplier: 1}, {env: pendulum, algo: hits, quantile: 0.1, srd_multiplier: 2}, {env: pendulum, algo: hits, quantile: 0.1, srd_multiplier: 4}]}
    smaller: {mean_of: [{env: pendulum, algo: hits, quantile: 0.5, srd_multiplier: 0.25}, {env: pendulum, algo: hits, quantile: 0.5, srd_multiplier: 0.5}, {env: pendulum, algo: hits, quantile: 0.5, srd_multiplier: 1}, {env: pendulum, algo: hits, quantile: 0.5, srd_multiplier: 2}, {env: pendulum, algo: hits, quantile: 0.5, srd_multiplier: 4}]}
  - id: H1.26
    source: {quote: "The best results on HiTS with SRD adaptation obtains using q = 0.25 for Drawbridge, q = 0.1 for Pendulum, q = 0.5 for Platforms, and any q for UR5Reacher."}
    hypothesis: H1
    text: "Platforms HiTS + ASRD does better with q = 0.5 than with q = 0.1 (mean over the five multipliers, per seed)."
    artefact: table1
    budget: paper
    larger: {mean_of: [{env: platforms, algo: hits, quantile: 0.5, srd_multiplier: 0.25}, {env: platforms, algo: hits, quantile: 0.5, srd_multiplier: 0.5}, {env: platforms, algo: hits, quantile: 0.5, srd_multiplier: 1}, {env: platforms, algo: hits, quantile: 0.5, srd_multiplier: 2}, {env: platforms, algo: hits, quantile: 0.5, srd_multiplier: 4}]}
    smaller: {mean_of: [{env: platforms, algo: hits, quantile: 0.1, srd_multiplier: 0.25}, {env: platforms, algo: hits, quantile: 0.1, srd_multiplier: 0.5}, {env: platforms, algo: hits, quantile: 0.1, srd_multiplier: 1}, {env: platforms, algo: hits, quantile: 0.1, srd_multiplier: 2}, {env: platforms, algo: hits, quantile: 0.1, srd_multiplier: 4}]}
  - id: H1.27
    source: {quote: "The best results on HiTS with SRD adaptation obtains using q = 0.25 for Drawbridge, q = 0.1 for Pendulum, q = 0.5 for Platforms, and any q for UR5Reacher."}
    hypothesis: H1
    text: "Platforms HiTS + ASRD does better with q = 0.5 than with q = 0.25 (mean over the five multipliers, per seed)."
    artefact: table1
    budget: paper
    larger: {mean_of: [{env: platforms, algo: hits, quantile: 0.5, srd_multiplier: 0.25}, {env: platforms, algo: hits, quantile: 0.5, srd_multiplier: 0.5}, {env: platforms, algo: hits, quantile: 0.5, srd_multiplier: 1}, {env: platforms, algo: hits, quantile: 0.5, srd_multiplier: 2}, {env: platforms, algo: hits, quantile: 0.5, srd_multiplier: 4}]}
    smaller: {mean_of: [{env: platforms, algo: hits, quantile: 0.25, srd_multiplier: 0.25}, {env: platforms, algo: hits, quantile: 0.25, srd_multiplier: 0.5}, {env: platforms, algo: hits, quantile: 0.25, srd_multiplier: 1}, {env: platforms, algo: hits, quantile: 0.25, srd_multiplier: 2}, {env: platforms, algo: hits, quantile: 0.25, srd_multiplier: 4}]}
  # ---------------------------------------------------------------- H2, Figure 5 (Platforms) and Table 2
  - id: H2.1
    source: {quote: "In both cases (left: vs. HAC, right: vs. HiTS), our method leads to distributions with smaller mean and variance."}
    hypothesis: H2
    text: "HAC + ASRD ends its high-level actions closer to the subgoal than HAC (smaller mean distance), in every training phase."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_mean
    phases: [1, 2, 3]
    larger: {algo: hac, quantile: null}
    smaller: {algo: hac, quantile: 0.5}
  - id: H2.2
    source: {quote: "In both cases (left: vs. HAC, right: vs. HiTS), our method leads to distributions with smaller mean and variance."}
    hypothesis: H2
    text: "HiTS + ASRD ends its high-level actions closer to the subgoal than HiTS (smaller mean distance), in every training phase."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_mean
    phases: [1, 2, 3]
    larger: {algo: hits, quantile: null}
    smaller: {algo: hits, quantile: 0.5}
  - id: H2.3
    source: {quote: "In both cases (left: vs. HAC, right: vs. HiTS), our method leads to distributions with smaller mean and variance."}
    hypothesis: H2
    text: "ASRD's distances to the subgoal have a smaller variance than fixed SRD's (HAC), in every phase."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_std
    phases: [1, 2, 3]
    larger: {algo: hac, quantile: null}
    smaller: {algo: hac, quantile: 0.5}
  - id: H2.4
    source: {quote: "In both cases (left: vs. HAC, right: vs. HiTS), our method leads to distributions with smaller mean and variance."}
    hypothesis: H2
    text: "ASRD's distances to the subgoal have a smaller variance than fixed SRD's (HiTS), in every phase."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_std
    phases: [1, 2, 3]
    larger: {algo: hits, quantile: null}
    smaller: {algo: hits, quantile: 0.5}
  - id: H2.5
    source: {quote: "The distribution change across training is evident for the HiTS+ASRD method where subgoal error forms distribution with a significantly thinner tail than HiTS."}
    hypothesis: H2
    text: "HiTS + ASRD's distance distribution has a thinner tail than HiTS's late in training (90th percentile, last phase)."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_p90
    phases: [3]
    larger: {algo: hits, quantile: null}
    smaller: {algo: hits, quantile: 0.5}
  - id: H2.6
    source: {quote: "Because, during the training, the LL performance increases and HL learns what the lower level is currently capable of, subgoals are getting gradually more reachable in terms of distance as the training progresses."}
    hypothesis: H2
    text: "Subgoals get more reachable as training goes on: HiTS + ASRD's mean distance is smaller in the last phase than in the first."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_mean
    larger: {algo: hits, quantile: 0.5, phase: 1}
    smaller: {algo: hits, quantile: 0.5, phase: 3}
  - id: H2.7
    source: {quote: "Because, during the training, the LL performance increases and HL learns what the lower level is currently capable of, subgoals are getting gradually more reachable in terms of distance as the training progresses."}
    hypothesis: H2
    text: "Subgoals get more reachable as training goes on: HAC + ASRD's mean distance is smaller in the last phase than in the first."
    artefact: figure5
    budget: paper-3seeds
    metric: subgoal_distance_mean
    larger: {algo: hac, quantile: 0.5, phase: 1}
    smaller: {algo: hac, quantile: 0.5, phase: 3}
  - id: H2.8
    source: {table: "Table 2"}
    hypothesis: H2
    text: "On Drawbridge, HAC + ASRD (q = 0.1) with window 1000 beats window 50 (98.5 % vs 88.9 %)."
    artefact: table2
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, window: 1000}
    smaller: {env: drawbridge, algo: hac, window: 50}
  - id: H2.9
    source: {table: "Table 2"}
    hypothesis: H2
    text: "On Drawbridge, HAC + ASRD (q = 0.1) with window 1000 beats window 500 (98.5 % vs 87.7 %)."
    artefact: table2
    budget: drawbridge-hac
    larger: {env: drawbridge, algo: hac, window: 1000}
    smaller: {env: drawbridge, algo: hac, window: 500}
  # ---- amended 2026-12-23: window length (Table 2); each block's quantile is fixed by paper/table2.yaml
  - id: H2.10
    source: {quote: "Clearly, HiTS method is less susceptible to window length changes in terms of final average performance than HAC."}
    hypothesis: H2
    text: "On Drawbridge, HAC + ASRD's success varies more across windows 50, 500 and 1000 than HiTS + ASRD's (per seed, largest minus smallest)."
    artefact: table2
    budget: paper
    larger: {range: [{env: drawbridge, algo: hac, window: 50}, {env: drawbridge, algo: hac, window: 500}, {env: drawbridge, algo: hac, window: 1000}]}
    smaller: {range: [{env: drawbridge, algo: hits, window: 50}, {env: drawbridge, algo: hits, window: 500}, {env: drawbridge, algo: hits, window: 1000}]}
  - id: H2.11
    source: {quote: "Clearly, HiTS method is less susceptible to window length changes in terms of final average performance than HAC."}
    hypothesis: H2
    text: "On Pendulum, HAC + ASRD's success varies more across windows 50, 500 and 1000 than HiTS + ASRD's (per seed, largest minus smallest)."
    artefact: table2
    budget: paper
    larger: {range: [{env: pendulum, algo: hac, window: 50}, {env: pendulum, algo: hac, window: 500}, {env: pendulum, algo: hac, window: 1000}]}
    smaller: {range: [{env: pendulum, algo: hits, window: 50}, {env: pendulum, algo: hits, window: 500}, {env: pendulum, algo: hits, window: 1000}]}
  - id: H2.12
    source: {quote: "Clearly, HiTS method is less susceptible to window length changes in terms of final average performance than HAC."}
    hypothesis: H2
    text: "On Platforms, HAC + ASRD's success varies more across windows 50, 500 and 1000 than HiTS + ASRD's (per seed, largest minus smallest)."
    artefact: table2
    budget: paper
    larger: {range: [{env: platforms, algo: hac, window: 50}, {env: platforms, algo: hac, window: 500}, {env: platforms, algo: hac, window: 1000}]}
    smaller: {range: [{env: platforms, algo: hits, window: 50}, {env: platforms, algo: hits, window: 500}, {env: platforms, algo: hits, window: 1000}]}
  - id: H2.13
    source: {quote: "Clearly, HiTS method is less susceptible to window length changes in terms of final average performance than HAC."}
    hypothesis: H2
    text: "On UR5Reacher, HAC + ASRD's success varies more across windows 50, 500 and 1000 than HiTS + ASRD's (per seed, largest minus smallest)."
    artefact: table2
    budget: paper
    larger: {range: [{env: ur5reacher, algo: hac, window: 50}, {env: ur5reacher, algo: hac, window: 500}, {env: ur5reacher, algo: hac, window: 1000}]}
    smaller: {range: [{env: ur5reacher, algo: hits, window: 50}, {env: ur5reacher, algo: hits, window: 500}, {env: ur5reacher, algo: hits, window: 1000}]}
  - id: H2.14
    source: {quote: "In fact, this is particularly noticeable in the HiTS algorithm, where using a smaller window length for learning HL actions leads to better performance in every environment."}
    hypothesis: H2
    text: "On Drawbridge, HiTS + ASRD with window 50 beats window 1000."
    artefact: table2
    budget: paper
    larger: {env: drawbridge, algo: hits, window: 50}
    smaller: {env: drawbridge, algo: hits, window: 1000}
  - id: H2.15
    source: {quote: "In fact, this is particularly noticeable in the HiTS algorithm, where using a smaller window length for learning HL actions leads to better performance in every environment."}
    hypothesis: H2
    text: "On Pendulum, HiTS + ASRD with window 50 beats window 1000."
    artefact: table2
    budget: paper
    larger: {env: pendulum, algo: hits, window: 50}
    smaller: {env: pendulum, algo: hits, window: 1000}
  - id: H2.16
    source: {quote: "In fact, this is particularly noticeable in the HiTS algorithm, where using a smaller window length for learning HL actions leads to better performance in every environment."}
    hypothesis: H2
    text: "On Platforms, HiTS + ASRD with window 50 beats window 1000."
    artefact: table2
    budget: paper
    larger: {env: platforms, algo: hits, window: 50}
    smaller: {env: platforms, algo: hits, window: 1000}
  - id: H2.17
    source: {quote: "In fact, this is particularly noticeable in the HiTS algorithm, where using a smaller window length for learning HL actions leads to better performance in every environment."}
    hypothesis: H2
    text: "On UR5Reacher, HiTS + ASRD with window 50 beats window 1000."
    artefact: table2
    budget: paper
    larger: {env: ur5reacher, algo: hits, window: 50}
    smaller: {env: ur5reacher, algo: hits, window: 1000}
