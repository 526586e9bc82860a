"""The original implementation measured on the machine of ``ORIGINAL_CPU``: one process, one torch
thread, no evaluation episodes, after learning started. (env, algo) -> (train env steps/s, peak RSS
in GB). A ratio to these speeds means something only on that CPU."""

ORIGINAL_CPU = "Intel(R) Xeon(R) Processor"

ORIGINAL = {
    ("drawbridge", "hits"): (140, 0.92), ("drawbridge", "hac"): (944, 0.79),
    ("platforms", "hits"): (190, 6.5), ("platforms", "hac"): (153, 6.2),
}


def vs_original(speed: float, env: str, algo: str, cpu: str) -> str:
    """``speed`` over the original's steps/s of (env, algo) as ``3.2×``; ``–`` where the original was not
    measured for it or was measured on another CPU than ``cpu``."""
    ref = ORIGINAL.get((env, algo))
    return f"{speed / ref[0]:.1f}×" if ref and cpu == ORIGINAL_CPU else "–"


def where_measured(cpu: str) -> str:
    """Where the original was measured, seen from a machine with CPU ``cpu``."""
    return "this machine" if cpu == ORIGINAL_CPU else ORIGINAL_CPU
