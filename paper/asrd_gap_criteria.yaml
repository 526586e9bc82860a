# Issue 33: what each hypothesis must show to count as explaining a gap, fixed on 2026-12-22
# before any of its runs (paper/asrd_gap.yaml) was trained, and applied unchanged.
#
# Metric: a run's final success (mean evaluation success over the evaluations in the last 10 % of
# its training steps, in percent), seeds 0-4, as everywhere in results/REPORT.md. Tests: the
# one-sided exact permutation test over seeds of paper/claims.yaml (difference of means; with 5
# seeds a side the smallest p is 1/252), alpha 0.05, no correction: there are at most six
# (hypothesis, gap) pairs, and REPORT.md states every p, so a reader can apply one.
alpha: 0.05
gaps:
  G1:
    text: "UR5Reacher HAC at goal tolerance x 0.1: ASRD q = 0.1 ends at 0.0 %, fixed SRD at 50.2 %; Figure 4 shows ASRD above fixed SRD"
    baseline: {artefact: figure4, budget: paper, cell: {env: ur5reacher, algo: hac, quantile: null, goal_tolerance_scale: 0.1}}
    ours: {artefact: figure4, budget: paper, cell: {env: ur5reacher, algo: hac, quantile: 0.1, goal_tolerance_scale: 0.1}}
    # the paper gives no number for Figure 4's cells; its claim is the direction
    explained_when: "the variant's final success is higher than fixed SRD's (the baseline cell) with p <= alpha"
  G2:
    text: "Drawbridge HAC, multiplier 1, q = 0.1: ours 81.2 % (ten seeds), the paper's 98.5 +- 1.8"
    paper: {mean: 98.5, std: 1.8}
    ours: {artefact: table1, budget: drawbridge-hac, cell: {env: drawbridge, algo: hac, quantile: 0.1, srd_multiplier: 1}}
    explained_when: "the variant's mean lies within the paper's mean +- 1 std (96.7 to 100.3), or it is higher than our per-dimension q = 0.1 cell (seeds 0-4) with p <= alpha"
hypotheses:
  q-order:
    text: "Figure 4 used another q than the 0.1 we chose; the collapse at x 0.1 depends on q"
    budget: q-order
    tests:
      - {gap: G1, variants: [{quantile: 0.25, goal_tolerance_scale: 0.1}, {quantile: 0.5, goal_tolerance_scale: 0.1}]}
    # explains G1 when either variant meets G1's criterion. Reported beside it, not judged: the
    # x 0.25 cells, and per seed whether it collapsed (some evaluation at >= 50 % success, and a
    # final success <= 10 %).
  joint:
    text: "ASRD's quantile is a joint fraction of subgoals reached in every dimension at once (§4), not a quantile per dimension (Algorithm 1)"
    budget: joint
    tests:
      - {gap: G1, variants: [{quantile: 0.1, goal_tolerance_scale: 0.1}]}
      - {gap: G2, variants: [{quantile: 0.1, srd_multiplier: 1}]}
  deterministic-tests:
    text: "Subgoals are tested with the deterministic lower-level policy (the paper's text), not the stochastic one (the original code)"
    budget: deterministic-tests
    tests:
      - {gap: G1, variants: [{quantile: 0.1, goal_tolerance_scale: 0.1}]}
      - {gap: G2, variants: [{quantile: 0.1, srd_multiplier: 1}]}
  # Added on 2026-12-24, before any of its runs, the gaps and their rules above unchanged. Not a reading of
  # the ASRD paper: a choice where the original code departs from the HAC paper, which ends a penalty
  # transition's target at the penalty (gamma = 0); the original code bootstraps it. Under ASRD's tight
  # epsilon nearly every tested subgoal fails (the deterministic-tests findings), and the top level's
  # mean Q falls to -100...-200 as it collapses. Reported beside it, not judged: fixed SRD with the same
  # option on both cells (were the variant above fixed SRD as committed but not above fixed SRD with
  # the option, the section says so), and per seed whether it collapsed.
  terminal-penalties:
    text: "Bootstrapped penalties pull the top level down (the original code); with the HAC paper's gamma = 0 for penalty transitions, the top level does not collapse under ASRD's tight epsilon"
    budget: terminal-penalties
    tests:
      - {gap: G1, variants: [{quantile: 0.1, goal_tolerance_scale: 0.1}]}
      - {gap: G2, variants: [{quantile: 0.1, srd_multiplier: 1}]}
# A hypothesis explains a gap when one of its variants meets that gap's criterion; "none explains it"
# is a verdict too, and REPORT.md then says what is left that could.
