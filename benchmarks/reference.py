"""The original implementation measured on this machine: one process, one torch thread, no
evaluation episodes, after learning started. (env, algo) -> (train env steps/s, peak RSS in GB)."""

ORIGINAL = {
    ("drawbridge", "hits"): (140, 0.92), ("drawbridge", "hac"): (944, 0.79),
    ("platforms", "hits"): (190, 6.5), ("platforms", "hac"): (153, 6.2),
}
