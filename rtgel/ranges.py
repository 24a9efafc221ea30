"""The ranges that mean something for the values that enter a fit, defined once for the library and
the command line (docs/design.md#errors).

A `Range` says what it refuses in one sentence (``must be a number in [0.5, 1), got 1e-08``): the
library raises it as a ValueError naming the argument (`Range.require`), the command line's argparse
types (rtgel.cli.options) as a usage error naming the option, so a value refused by one is refused
by the other in the same words. NaN passes every comparison, so finiteness is tested first.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

#: A number as a CSV cell or an option writes it: ASCII digits, an optional point and exponent (the groups
#: are unambiguous, so a long text is matched in linear time). float() takes more and reads it silently:
#: '1_2' as 12, '1e5_0' as 1e50, Arabic-Indic or fullwidth digits ('١٢', '１２') as 12.
_PLAIN_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
#: The words float() reads as NaN or infinity (any case, signed): refused as non-finite, not as text.
_NON_FINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)


def spelled_as_number(text: str) -> bool:
    """Whether `text` (stripped) spells a number as a CSV file or a command line does: plain decimal digits,
    or one of the words for NaN and infinity (which the ranges then refuse as non-finite)."""
    return bool(_PLAIN_NUMBER.fullmatch(text) or _NON_FINITE.fullmatch(text))


@dataclass(frozen=True)
class Range:
    """Finite numbers from low to high (None: unbounded); low_open / high_open exclude an end point."""

    low: float | None = None
    high: float | None = None
    low_open: bool = True
    high_open: bool = False

    def interval(self) -> str:
        left = "-inf" if self.low is None else f"{self.low:g}"
        right = "inf" if self.high is None else f"{self.high:g}"
        opening = "(" if self.low_open or self.low is None else "["
        closing = ")" if self.high_open or self.high is None else "]"
        return f"{opening}{left}, {right}{closing}"

    def problem(self, value, shown=None) -> str | None:
        """Why `value` is refused (`shown`: how to quote it, e.g. as typed), or None."""
        shown = value if shown is None else shown
        if not math.isfinite(value):
            return f"must be a finite number, got {shown}"
        below = self.low is not None and (value <= self.low if self.low_open else value < self.low)
        above = self.high is not None and (value >= self.high if self.high_open else value > self.high)
        if not (below or above):
            return None
        plain = (self.low == 0 and self.low_open and self.high is None) or (value <= 0 and self.low is not None and self.low > 0)
        return f"must be {'a positive finite number' if plain else f'a number in {self.interval()}'}, got {shown}"

    def require(self, value, name: str):
        """`value` as a float, or ValueError naming `name` with the problem."""
        if isinstance(value, bool):  # float(True) is 1.0, but a yes/no is no quantity
            raise ValueError(f"{name} must be a number, got {value!r}")
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be a number, got {value!r}") from None
        problem = self.problem(number)
        if problem is not None:
            raise ValueError(f"{name} {problem}")
        return number


def level_text(level) -> str:
    """A confidence level as written in every output, to twelve digits: 0.9999999 stays itself (not 1, as
    six significant digits would round it, which is no level)."""
    return f"{float(level):.12g}"


def level_percent(level) -> str:
    """A confidence level in percent, to ten digits: 95%, 99.99999%."""
    return f"{100 * float(level):.10g}%"


#: A confidence level in [0.5, 1): below one half an "interval" is narrower than the estimate's own
#: uncertainty and its ends can leave the parameter's range (a negative alpha~ at 1e-8).
LEVEL = Range(0.5, 1, low_open=False, high_open=True)
#: A relative measurement error (sd / value) in [1e-6, 1): at 1 and above a height could as well be
#: zero or negative; below a millionth no height is measured and the weights 1/sd^2 overflow.
RELATIVE_ERROR = Range(1e-6, 1, low_open=False, high_open=True)
#: beta of Eqs. 2-3 (the drop's stretch exponent), in (0, 1).
BETA = Range(0, 1, high_open=True)

# Physical ranges of the process values: wide enough for any melt and spin coater, narrow enough that l_c,
# g_eff and G stay finite numbers a fit can use (1e-308 or 1e308 under- or overflow on the way). The
# command line's options and the config's melts, cylinders and experiments take them (rtgel.config).
#: melt density (kg/m^3): from a foam to the densest metal
DENSITY = Range(1.0, 1e5, low_open=False)
#: surface tension (N/m): from a surfactant solution to a liquid metal
SURFACE_TENSION = Range(1e-4, 10.0, low_open=False)
#: cylinder radius (m)
RADIUS = Range(1e-4, 100.0, low_open=False)
#: rotation speed (rpm)
SPEED = Range(0, 1e6)
#: acceleration jump g_eff (m/s^2)
ACCELERATION = Range(1e-6, 1e9, low_open=False)
#: shear modulus G (Pa): from the softest gel to steel
MODULUS = Range(1e-6, 1e12, low_open=False)
#: alpha~ = rho g_eff l_c / G of a design (the fits search 1e-3 to 60; the paper's hairs tear off near alpha = 20):
#: beyond 1e3 a stretch model's hairs are longer than any drop could be drawn, so no prediction is made there.
ALPHA_TILDE = Range(1e-3, 1e3, low_open=False)
#: compare's relative tolerance, in [0, 1): at 1 and above |a - b| <= rtol max(|a|, |b|) passes any two
#: numbers of one sign, so the comparison would say nothing.
RELATIVE_TOLERANCE = Range(0, 1, low_open=False, high_open=True)
