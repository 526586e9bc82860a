"""Experiments: the paper's artefacts as specs, trained in sweeps, read back, and reported.

Four subpackages, each importing only those above it in this list, and one module that ties them:

- ``sweeps``: planning and running. A spec (``paper/*.yaml``) under a budget expands into runs
  with content-addressed ids, grouped into trainer processes, trained locally or through Slurm
  and resumed where they stopped; what the committed results already hold, and what the rest costs.
- ``results``: reading what runs wrote. The paper's metric per cell, tests over seeds, tables,
  plots, phase-by-phase diagnosis, per-method summaries, the paper's own numbers beside ours.
- ``studies``: studies that train beyond a spec. ``ablate`` (fixed SRD at ASRD's final ε) and
  ``tune`` (choosing q by successive halving).
- ``report``: this repository's ``results/REPORT.md``. The claims file and its verdicts, the first
  screen, the heat map, the envs outside the paper, and ``build`` (one function per section).
- ``reproduce``: one artefact end to end: the coverage of its plan, training the missing runs if
  asked, and rendering its tables and figures.
"""
