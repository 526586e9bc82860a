# Table 2 of the paper (§5.4, H2): influence of the ASRD window length (50, 500, 1000) on the final
# success rate of HAC+ASRD and HiTS+ASRD.
#
# The paper does not name the quantile order or SRD multiplier behind each cell. Its window-1000
# column equals Table 1's SRD-multiplier-1 cell of exactly one quantile per env and algorithm, so
# every block below uses multiplier 1 and that quantile:
#   Drawbridge HAC   98.5 ± 1.8  = Table 1 q=0.1            (q=0.25: 78.2, q=0.5: 2.4)
#   Drawbridge HiTS  99.9 ± 0.1  = Table 1 q=0.1            (q=0.25 and q=0.5 are 99.9 ± 0.0)
#   Pendulum HAC     80.0 ± 7.1  = Table 1 q=0.25
#   Pendulum HiTS    91.1 ± 3.6  = Table 1 q=0.1
#   Platforms HAC    35.1 ± 18.2 = Table 1 q=0.5
#   Platforms HiTS   75.7 ± 22.8 = Table 1 q=0.5
#   UR5Reacher HAC   99.8 ± 0.1  = Table 1 q=0.25 and q=0.5 (ambiguous); we take q=0.5, the order
#                    §5.3 names as HAC's best on UR5Reacher
#   UR5Reacher HiTS  100 ± 0     = every q (ambiguous); we take q=0.1 (§5.3: "any q for UR5Reacher")
# The OCR of Drawbridge HiTS window 500 reads "98.5 ± 1"; we record 98.5 ± 1.0.
artefact: table2
title: "Final success rate (%) of ASRD vs window length"
paper_ref: "Table 2"
seeds: [0, 1, 2, 3, 4]
blocks:
  - {env: drawbridge, algo: hac,  quantile: 0.1,  srd_multiplier: 1, window: [50, 500, 1000]}
  - {env: drawbridge, algo: hits, quantile: 0.1,  srd_multiplier: 1, window: [50, 500, 1000]}
  - {env: pendulum,   algo: hac,  quantile: 0.25, srd_multiplier: 1, window: [50, 500, 1000]}
  - {env: pendulum,   algo: hits, quantile: 0.1,  srd_multiplier: 1, window: [50, 500, 1000]}
  - {env: platforms,  algo: hac,  quantile: 0.5,  srd_multiplier: 1, window: [50, 500, 1000]}
  - {env: platforms,  algo: hits, quantile: 0.5,  srd_multiplier: 1, window: [50, 500, 1000]}
  - {env: ur5reacher, algo: hac,  quantile: 0.5,  srd_multiplier: 1, window: [50, 500, 1000]}
  - {env: ur5reacher, algo: hits, quantile: 0.1,  srd_multiplier: 1, window: [50, 500, 1000]}
render:
  kind: table
  rows: [env, algo]
  columns: window
reported:
  # window:                          50            500            1000
  - {env: drawbridge, algo: hac,  values: ["88.9 ± 15.7", "87.7 ± 17.3", "98.5 ± 1.8"]}
  - {env: drawbridge, algo: hits, values: ["99.9 ± 0.1", "98.5 ± 1.0", "99.9 ± 0.1"], note: "window 500 std is '1' in the OCR"}
  - {env: pendulum,   algo: hac,  values: ["87.0 ± 3.0", "76.0 ± 16.5", "80.0 ± 7.1"]}
  - {env: pendulum,   algo: hits, values: ["91.4 ± 2.6", "90.3 ± 2.8", "91.1 ± 3.6"]}
  - {env: platforms,  algo: hac,  values: ["21.0 ± 29.8", "50.6 ± 14.7", "35.1 ± 18.2"]}
  - {env: platforms,  algo: hits, values: ["99.3 ± 0.2", "64.0 ± 45.3", "75.7 ± 22.8"]}
  - {env: ur5reacher, algo: hac,  values: ["99.8 ± 0.1", "99.5 ± 0.2", "99.8 ± 0.1"]}
  - {env: ur5reacher, algo: hits, values: ["100.0 ± 0.0", "100.0 ± 0.0", "100.0 ± 0.0"]}
budgets:
  # The reproduction campaign: windows 50 and 500 are trained here; window 1000 is the same run
  # (same id) as Table 1's Drawbridge HAC q = 0.1, multiplier 1 cell of budget drawbridge-hac.
  drawbridge-hac:
    description: "paper steps; Drawbridge HAC (q = 0.1, multiplier 1), windows 50, 500 and 1000, 5 seeds"
    steps_scale: 1.0
    restrict: {env: [drawbridge], algo: [hac]}
    members_per_process: 5
  # Issue 32, items 3 and 4: the HiTS windows of every env but Platforms (the paper's window claims
  # are about HiTS), then HAC's on Pendulum and UR5Reacher. Window 1000 is Table 1's multiplier-1
  # cell of the block's quantile (same id): found where trained, trained here where not.
  hits:
    description: "paper steps; HiTS on Drawbridge, Pendulum and UR5Reacher, windows 50, 500 and 1000, 5 seeds"
    steps_scale: 1.0
    restrict: {env: [drawbridge, pendulum, ur5reacher], algo: [hits]}
    members_per_process: 5
  hac-pendulum-ur5reacher:
    description: "paper steps; HAC on Pendulum and UR5Reacher, windows 50, 500 and 1000, 5 seeds"
    steps_scale: 1.0
    restrict: {env: [pendulum, ur5reacher], algo: [hac]}
    members_per_process: 5
