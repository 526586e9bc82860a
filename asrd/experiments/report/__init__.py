"""This repository's ``results/REPORT.md``: the paper's claims, ours beside them, and verdicts.

- ``claims``: ``paper/claims.yaml``, its cells, metrics and verdict rules;
- ``first_screen``: the opening (coverage, verdicts, the headline cells, the figures);
- ``heatmap``: Table 1 as ours minus the paper;
- ``other_envs``: asrd on envs outside the paper beside a flat agent;
- ``asrd_gap``: why ASRD's gain does not reproduce here, by ``paper/asrd_gap_criteria.yaml``;
- ``build``: the whole report, one function per section.
"""
