"""Planning and running sweeps.

- ``spec``: the YAML schema of one paper artefact (``paper/*.yaml``) and its validation;
- ``budgets``: named compute budgets (``paper``, ``short``, ``smoke``, and a spec's own);
- ``grid``: a spec under a budget expanded into runs with stable ids, grouped into processes;
- ``memory`` and ``cost``: a process's peak memory, and what the missing runs cost in time;
- ``store``: the sweep folder (which process holds which run, done / failed / partial);
- ``backends``, ``slurm``, ``split_run`` and ``sweep``: running the processes (a local pool,
  submitit / Slurm, one run's seeds split over processes) and resuming them;
- ``committed``, ``coverage_cost``, ``progress`` and ``dry_run``: what the committed results hold,
  what the rest would cost, how far a process has come, and the plan printed before training.
"""
