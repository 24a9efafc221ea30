"""argparse types of the numeric options: a finite number in the option's range, or a usage error.

A type that raises ``argparse.ArgumentTypeError`` makes argparse print the usage and
``error: argument --lc-mm: must be a positive finite number, got -0.4`` and exit with code 2, the
code of every other bad usage. NaN passes every comparison-based check (each comparison is false),
so each type tests finiteness first. Each physical quantity has a range that means something (a
confidence level in [0.5, 1), a density of 1 to 1e5 kg/m^3, ...): a finite but absurd value (1e-308,
1e308) would otherwise under- or overflow in l_c, g_eff or G and come out as a result.

``require_output_apart``: an output option that names one of the command's inputs, or a path inside
an input folder, is refused before anything is written; ``require_output_file``: one that names a
directory, FIFO or device, or a file in no existing folder, is refused before the work.
"""

from __future__ import annotations

import argparse
import contextlib
import os
from pathlib import Path

from ..ranges import (ACCELERATION, ALPHA_TILDE, BETA, DENSITY, LEVEL, MODULUS, RADIUS, RELATIVE_ERROR, RELATIVE_TOLERANCE, SPEED, SURFACE_TENSION,
                      Range, spelled_as_number)


def range_type(allowed: Range):
    """An argparse type accepting the finite floats of `allowed` (rtgel.ranges), refusing the others in
    the words the library uses for the same value."""

    def parse(text):
        if not spelled_as_number(text.strip()):  # float() would read '6_00' as 600, '１２' as 12
            raise argparse.ArgumentTypeError(f"not a plain decimal number: {text!r} (digits 0-9, a point, an exponent)")
        v = float(text)
        problem = allowed.problem(v, shown=text)
        if problem is not None:
            raise argparse.ArgumentTypeError(problem)
        return v

    return parse


def number(low=None, high=None, *, low_open=True, high_open=False):
    """An argparse type accepting a finite float in the interval from low to high (None: unbounded);
    low_open / high_open exclude the end points (default: low excluded, high included)."""
    return range_type(Range(low, high, low_open, high_open))


#: The ranges of the values that enter a fit through the library too (rtgel.ranges: one definition).
level = range_type(LEVEL)
relative_error = range_type(RELATIVE_ERROR)
beta_exponent = range_type(BETA)

# Physical ranges (rtgel.ranges: the config's melts and experiments take the same ones).
density = range_type(DENSITY)
surface_tension = range_type(SURFACE_TENSION)
radius = range_type(RADIUS)
speed = range_type(SPEED)
relative_tolerance = range_type(RELATIVE_TOLERANCE)
#: capillary length (mm)
capillary_length_mm = number(1e-4, 1e4, low_open=False)
#: acceleration jump (m/s^2)
acceleration = range_type(ACCELERATION)
#: shear modulus (Pa): from the softest gel to steel
modulus = range_type(MODULUS)
#: mu of the log-normal of h0/l_c: the median drop between e^-5 and e^5 l_c
log_median = number(-5.0, 5.0, low_open=False)
#: sigma of the log-normal of log(h0/l_c)
log_sd = number(1e-3, 5.0, low_open=False)
#: the cut h0/l_c of the log-normal (the stability limit is 2.1528)
cut = number(0.1, 10.0, low_open=False)
#: alpha~ = rho g_eff l_c / G of a design target
alpha_tilde = range_type(ALPHA_TILDE)
#: a hair height (mm)
height_mm = number(1e-6, 1e4, low_open=False)


def _same_file(a: Path, b: Path) -> bool:
    """True when a and b are one file: the same resolved path, or (both existing) the same inode (a hard link)."""
    if a.resolve() == b.resolve():
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def require_output_apart(output, option, inputs):
    """ValueError naming `option` when the output path is one of the `inputs` (an archive, a config) or lies
    inside one of them that is a folder (a compared results folder): checked before anything is written,
    so that no output replaces what it was made from."""
    out = Path(output)
    for source in map(Path, inputs):
        if _same_file(out, source):
            raise ValueError(f"{option} {output}: is the input {source}; writing there would replace it (choose another file)")
        if source.is_dir() and out.resolve().is_relative_to(source.resolve()):
            raise ValueError(f"{option} {output}: lies inside the compared folder {source}; writing there would change "
                             "what is compared (choose a file outside it)")


@contextlib.contextmanager
def named_by(option, hint=""):
    """Re-raise a MeasurementError of what the block reads (its message begins with the file) as a
    ValueError that begins with `option`, so that the user sees which option named the file."""
    from ..measurements import MeasurementError

    try:
        yield
    except MeasurementError as exc:
        raise ValueError(f"{option} {exc}{hint}") from None


def require_output_file(output, option):
    """ValueError naming `option` when the output path cannot become a file: an existing directory, FIFO,
    socket or device (the report is renamed into place, rtgel.datasets.atomic_path), or a path in a folder
    that does not exist. Checked by stat before the command's work, so that no comparison is made for
    nothing."""
    from ..measurements import require_regular_file

    out = Path(output)
    if os.path.lexists(out):
        with named_by(option, " (choose a file name)"):
            require_regular_file(out, "report")
    elif not out.parent.is_dir():
        why = f"{out.parent} is not a folder" if os.path.lexists(out.parent) else f"the folder {out.parent} does not exist"
        raise ValueError(f"{option} {output}: {why}")
