"""argparse types of the numeric options: a finite number in the option's range, or a usage error.

A type that raises ``argparse.ArgumentTypeError`` makes argparse print the usage and
``error: argument --lc-mm: must be a positive finite number, got -0.4`` and exit with code 2, the
code of every other bad usage. NaN passes every comparison-based check (each comparison is false),
so each type tests finiteness first.
"""

from __future__ import annotations

import argparse
import math


def number(low=None, high=None, *, low_open=True, high_open=False):
    """An argparse type accepting a finite float in the interval from low to high (None: unbounded);
    low_open / high_open exclude the end points (default: low excluded, high included)."""

    def interval():
        left = "-inf" if low is None else f"{low:g}"
        right = "inf" if high is None else f"{high:g}"
        return f"{'(' if low_open or low is None else '['}{left}, {right}{')' if high_open or high is None else ']'}"

    def parse(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
        if not math.isfinite(v):
            raise argparse.ArgumentTypeError(f"must be a finite number, got {text}")
        below = low is not None and (v <= low if low_open else v < low)
        above = high is not None and (v >= high if high_open else v > high)
        if below or above:
            what = "a positive finite number" if (low == 0 and low_open and high is None) else f"a number in {interval()}"
            raise argparse.ArgumentTypeError(f"must be {what}, got {text}")
        return v

    return parse


#: A length, density, speed, modulus ...: finite and > 0.
positive = number(0)
#: A confidence level: strictly between 0 and 1.
level = number(0, 1, high_open=True)
