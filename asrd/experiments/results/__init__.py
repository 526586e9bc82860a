"""Reading results: what finished runs wrote, as the paper reports it.

- ``aggregate``: the paper's metric per cell (mean ± std over seeds, bootstrap CI, IQM);
- ``significance``: the one-sided exact permutation test over seeds and the CI of a difference;
- ``references``: the paper's own final success of a cell, wherever a spec reports it;
- ``tables`` and ``plots``: rendering into Markdown, LaTeX, PNG and PDF;
- ``diagnose`` and ``summaries``: a member's training phase by phase, and ``asrd summarize``;
- ``methods``: final success and speed per method over any run folders.
"""
