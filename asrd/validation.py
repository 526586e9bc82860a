"""The value tests and the "did you mean" hint shared by the validators of run configs
(``asrd.config``), experiment specs (``asrd.experiments.sweeps.spec``) and budgets
(``asrd.experiments.sweeps.budgets``). Each validator raises its own error type naming the field."""

from __future__ import annotations

import difflib
import math
from typing import Any


def is_int(x: Any) -> bool:
    """An integer, and not a bool (YAML's ``true`` is no count)."""
    return isinstance(x, int) and not isinstance(x, bool)


def is_num(x: Any) -> bool:
    """A finite int or float, and not a bool."""
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def suggest(word: str, options: list[str], fold_case: bool = False) -> str:
    """`` (did you mean 'x'?)`` for the closest option to a mistyped word, else the empty string;
    ``fold_case``: compared in lower case (the option is shown as given)."""
    if fold_case:
        by_key = {o.lower(): o for o in reversed(options)}  # the first of options that fold alike
        close = difflib.get_close_matches(word.lower(), list(by_key), n=1, cutoff=0.6)
        return f" (did you mean '{by_key[close[0]]}'?)" if close else ""
    close = difflib.get_close_matches(word, options, n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""
