"""Experiments: paper specs, grid expansion, sweeps, aggregation, tables and plots.

- ``spec``: the YAML schema of one paper artefact (``paper/*.yaml``) and its validation;
- ``budgets``: named compute budgets (``paper``, ``short``, ``smoke``);
- ``grid``: expansion of a spec under a budget into runs with stable ids, grouped into processes;
- ``store``: the sweep folder (which process holds which run, done / failed / partial);
- ``sweep`` and ``backends``: running the processes (local pool or submitit / Slurm);
- ``aggregate``: the paper's metric per cell (mean ± std over seeds, bootstrap CI, IQM);
- ``tables`` and ``plots``: rendering into Markdown, LaTeX, PNG and PDF;
- ``reproduce``: sweep + aggregate + render one artefact.
"""
