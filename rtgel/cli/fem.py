"""`python -m rtgel fem-threshold --kH X`: the FEM's elastic Rayleigh–Taylor threshold of a flat layer
against the published formula (Mora, Phou, Fromental & Pomeau, PRL 2014; rtgel.fem.flat_layer).

Exit 0 with the result, 2 on bad options (naming the option) or a failed search.
"""

from __future__ import annotations

import argparse
import json
import math

HELP = "the FEM's Rayleigh–Taylor threshold of a flat layer against the published formula"
DESCRIPTION = """\
A neo-Hookean layer of thickness H = 1, bonded at z = 0, its free surface facing the body force,
fills the axisymmetric cell of radius Rc = j_{1,1} H / X, so X = k_1 H is the wavenumber of the
cell's fundamental mode J0(k_1 r). The threshold alpha = rho g H / G is bisected on the inertia of
the project's tangent at the trivial base state; the formula's value is the minimum over the cell's
modes J0(k_n r) of alpha*(k_n H) (docs/physics.md#flat-layer-threshold).

The inertia count is a dense LDL^T in LAPACK: on a busy machine its threads slow it down many times
over; run with OPENBLAS_NUM_THREADS=1 (OMP_NUM_THREADS=1, MKL_NUM_THREADS=1 for other BLAS builds).
"""


def register(subparsers):
    p = subparsers.add_parser("fem-threshold", help=HELP, description=DESCRIPTION,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--kH", type=float, required=True, metavar="X",
                   help="k_1 H of the cell's fundamental mode (> 0; the formula's minimum is at 2.1195)")
    p.add_argument("--maxh", type=float, default=None,
                   help="element size in units of H (default: resolves the modes near the threshold)")
    p.add_argument("--rtol", type=float, default=1e-5,
                   help="relative width of the final alpha bracket (default 1e-5)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(func=run_threshold)


def _check_options(args) -> None:
    """ValueError naming the option unless kH and maxh are positive and finite and 0 < rtol < 1."""
    from ..fem.flat_layer import KH_RANGE, MAX_DENSE_DOFS, cell_radius, default_maxh, estimated_dofs

    if not (math.isfinite(args.kH) and args.kH > 0):
        raise ValueError(f"--kH must be a positive finite number, not {args.kH}")
    low, high = KH_RANGE
    if not low <= args.kH <= high:
        raise ValueError(f"--kH must lie in [{low:g}, {high:g}] (below, the cell is wider than {cell_radius(low):.3g} H; above, "
                         f"the threshold ~ 2 kH is beyond the search), not {args.kH:g}")
    if args.maxh is not None and not (math.isfinite(args.maxh) and 0 < args.maxh <= 1):
        raise ValueError(f"--maxh must be a number in (0, 1] (units of H: one element across the layer at most), not {args.maxh}")
    maxh = default_maxh(args.kH) if args.maxh is None else args.maxh
    if (estimate := estimated_dofs(args.kH, 1.0, maxh)) > MAX_DENSE_DOFS:
        # a tiny maxh overflows the estimate: say how large, not "inf"
        count = f"about {estimate:.3g}" if math.isfinite(estimate) else "more than 1e308"
        raise ValueError(f"--maxh {maxh:.3g} would mesh the cell with {count} dofs, beyond the dense inertia "
                         f"count's {MAX_DENSE_DOFS}: pass a larger --maxh")
    # a bracket narrower than ~1e-10 of its end cannot be bisected in doubles (the loop would never stop)
    if not (math.isfinite(args.rtol) and 1e-10 <= args.rtol < 1):
        raise ValueError(f"--rtol must lie in [1e-10, 1), not {args.rtol}")


def run_threshold(args) -> int:
    """Bisect the flat layer's threshold for `args.kH` and print it beside the formula's."""
    from ..fem.flat_layer import fem_threshold

    _check_options(args)
    try:
        result = fem_threshold(args.kH, maxh=args.maxh, rtol=args.rtol)
    except RuntimeError as exc:
        raise ValueError(str(exc)) from exc
    out = {k: v for k, v in result.as_dict().items() if k != "counts"}
    if args.json:
        print(json.dumps(out, indent=1))
        return 0
    m = out["mesh"]
    print(f"flat layer, k1 H = {out['kH']:g} (cell radius Rc = {m['Rc']:.6g} H)")
    print(f"  alpha_critical  {out['alpha_critical']:.6f}  (FEM, mode n = {out['mode']}, "
          f"bracket [{out['bracket'][0]:.6f}, {out['bracket'][1]:.6f}])")
    print(f"  alpha_formula   {out['alpha_formula']:.6f}  (Mora et al. 2014, mode n = {out['mode_formula']})")
    print(f"  relative error  {out['relative_error']:+.2e}")
    print(f"  mesh            {m['elements']} triangles, {m['dofs']} dofs (P{m['order']}/P{m['order'] - 1}), "
          f"maxh = {m['maxh']:.4g} H")
    return 0
