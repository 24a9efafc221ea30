"""Reach of the adaptive FEM against its refinement budget: resolution or localisation (issue 23).

Per drop (rtgel.pendant.pendant_drop(h0), the FEM settings of config.yaml, alpha to fem.alpha_max)
and per refinement budget (fem.adapt.max_dofs in --max-dofs, max_refinements --max-refinements so
that it does not bind), plus one run per --thresholds pair (j_threshold/mark_threshold, at
--thresholds-dofs): stop_reason, alpha_stop, final dofs, refinements, solver CPU, lambda at
alpha = 12, 16, 20 on valid points, and at the last valid point where the worst sampled det F sits
(reference r, z in l_c, its value and the size of its element) with the strain there (largest
principal stretch and 2W/G at that sample point) and the largest of each over the whole cell; the
largest 2W/G over the cell at alpha = 12, 14, 16 (a strain growing without bound at one place
under refinement, at fixed alpha, would be localisation: docs/physics.md#reach-against-the-refinement-budget).

The extra observables are read at every recorded point by wrapping rtgel.fem.validity.Tracker.point
(the solve itself is unchanged); their CPU is measured and subtracted from the curve's.
One thread. Not a test: run it by hand (minutes to an hour per drop on a loaded machine),

    python benchmarks/fem_reach.py [--h0 1.0] [--max-dofs 12000 25000 50000 100000] [--thresholds 1.15/1.05]
                                   [--mesh '{"film_layers": 3}'] [--element p3bubble_p2disc [--order 3]]

--element replaces fem.element for every run (and fem.mesh.order by the element's own order, where it
has one: p3bubble_p2disc 3, p2bubble_p1disc 2; --order overrides it).
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import yaml  # noqa: E402

import rtgel.fem.validity as validity  # noqa: E402
from rtgel.config import solve_drop_settings  # noqa: E402
from rtgel.fem.adapt import adapt_from_config  # noqa: E402
from rtgel.fem.curves import alpha_grid, solve_drop  # noqa: E402
from rtgel.fem.neohooke import BUBBLE_ELEMENTS, ELEMENTS  # noqa: E402
from rtgel.pendant import pendant_drop  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
LAMBDA_AT = (12.0, 16.0, 20.0)
STRAIN_AT = (12.0, 14.0, 16.0)


def strain_observables(problem) -> dict:
    """At the sample points of the validity check (NeoHookeanCell._sample_points): where the worst
    |log det F| sits, its det F, its element's size, the largest principal stretch and 2W/G there,
    and the largest of each over the cell with their places (reference coordinates, l_c)."""
    import ngsolve as ng

    samples = problem._sample_points()
    g = ng.Grad(problem.u)
    cf = ng.CF((problem._J, problem.energy_density_2W(), g[0, 0], g[0, 1], g[1, 0], g[1, 1], problem.u[0] / ng.x))
    v = np.asarray(cf(samples)).reshape(-1, 7)
    J, two_w = v[:, 0], v[:, 1]
    a, b, c, d = 1 + v[:, 2], v[:, 3], v[:, 4], 1 + v[:, 5]
    # in-plane principal stretches: singular values of [[a, b], [c, d]] (F_rr, F_rz; F_zr, F_zz)
    tr, det = a * a + b * b + c * c + d * d, a * d - b * c
    in_plane = np.sqrt(0.5 * (tr + np.sqrt(np.maximum(tr * tr - 4 * det * det, 0.0))))
    stretch = np.maximum(in_plane, np.abs(1 + v[:, 6]))  # and the hoop stretch 1 + u_r / r
    rz = problem._sample_rz
    per_element = len(J) // problem.cell.mesh.ne
    area = np.asarray(ng.Integrate(ng.CF(1.0) * ng.dx, problem.cell.mesh, element_wise=True))
    k = int(np.argmax(np.abs(np.log(np.where(J > 0, J, 1e-300)))))
    kw, ks = int(np.argmax(two_w)), int(np.argmax(stretch))
    return dict(J_worst=float(J[k]), J_r=float(rz[k, 0]), J_z=float(rz[k, 1]),
                J_h=float(math.sqrt(2 * area[k // per_element])), stretch_at_J=float(stretch[k]),
                two_w_at_J=float(two_w[k]), two_w_max=float(two_w[kw]), two_w_r=float(rz[kw, 0]),
                two_w_z=float(rz[kw, 1]), stretch_max=float(stretch[ks]), stretch_r=float(rz[ks, 0]),
                stretch_z=float(rz[ks, 1]))


class Observer:
    """Wraps Tracker.point to keep strain_observables per recorded alpha (the last record of an alpha
    wins: after a refinement the continuation records that alpha again), and their CPU."""

    def __init__(self):
        self.points, self.cpu_s = {}, 0.0
        self._original = validity.Tracker.point

    def __enter__(self):
        observer = self

        def point(tracker, p):
            observer._original(tracker, p)
            t0 = time.process_time()
            observer.points[float(p.alpha)] = dict(strain_observables(tracker.problem), valid=bool(p.valid))
            observer.cpu_s += time.process_time() - t0

        validity.Tracker.point = point
        return self

    def __exit__(self, *exc):
        validity.Tracker.point = self._original


def run(h0, cfg, adapt):
    """One drop's curve with these refinement settings: (dataset, observed points, solver CPU s)."""
    drop = pendant_drop(h0)
    t = time.process_time()
    with Observer() as obs:
        ds = solve_drop(drop.r, drop.z, alpha_grid(cfg["alpha_max"], cfg["alpha_step"]), [],
                        **{**solve_drop_settings(cfg), "adapt": adapt})
    return ds, obs.points, time.process_time() - t - obs.cpu_s


def valid_at(ds, name, alpha):
    """The variable at alpha on a valid point, NaN elsewhere."""
    if alpha not in ds.alpha.values or not int(ds.valid.sel(alpha=alpha)):
        return float("nan")
    return float(ds[name].sel(alpha=alpha))


def row(label, h0, ds, points, cpu) -> dict:
    """The table's entries of one run."""
    last = float(ds.alpha_valid_max)
    here = points.get(last, {})
    beyond = [a for a in sorted(points) if a > last]
    first_invalid = points[beyond[0]] if beyond else {}
    ref = ds.refinement_alpha.values[np.isfinite(ds.refinement_alpha.values)]
    return dict(
        setting=label, h0=h0, stop_reason=ds.attrs["stop_reason"], alpha_stop=float(ds.alpha_stop),
        dofs=int(ds.n_dofs), refinements=int(ds.n_refinements), refinement_alphas=[float(a) for a in ref],
        cpu_s=cpu, **{f"lambda_{a:g}": valid_at(ds, "stretch", a) for a in LAMBDA_AT},
        alpha_valid_max=last, **{f"last_{k}": v for k, v in here.items() if k != "valid"},
        invalid_alpha=beyond[0] if beyond else float("nan"),
        invalid_J=first_invalid.get("J_worst", float("nan")), invalid_r=first_invalid.get("J_r", float("nan")),
        invalid_z=first_invalid.get("J_z", float("nan")),
        **{f"two_w_max_{a:g}": points[a]["two_w_max"] if a in points and points[a]["valid"] else float("nan")
           for a in STRAIN_AT},
        **{f"stretch_max_{a:g}": points[a]["stretch_max"] if a in points and points[a]["valid"] else float("nan")
           for a in STRAIN_AT},
        points={f"{a:g}": dict(v, stretch=float(ds.stretch.sel(alpha=a))) for a, v in sorted(points.items())},
    )


def print_row(d) -> None:
    lam = " / ".join(f"{d[f'lambda_{a:g}']:.6g}" for a in LAMBDA_AT)
    w = " / ".join(f"{d[f'two_w_max_{a:g}']:.4g}" for a in STRAIN_AT)
    print(f"{d['h0']:g} | {d['setting']} | {d['stop_reason']} {d['alpha_stop']:.4g} | {d['dofs']} | "
          f"{d['refinements']} ({', '.join(f'{a:g}' for a in d['refinement_alphas'])}) | {d['cpu_s']:.0f} s | {lam} | "
          f"J {d.get('last_J_worst', float('nan')):.3f} at ({d.get('last_J_r', float('nan')):.4f}, "
          f"{d.get('last_J_z', float('nan')):.4f}), h {d.get('last_J_h', float('nan')):.4f}; "
          f"stretch {d.get('last_stretch_at_J', float('nan')):.3f}, 2W/G {d.get('last_two_w_at_J', float('nan')):.3g} | "
          f"max 2W/G {d.get('last_two_w_max', float('nan')):.4g} at ({d.get('last_two_w_r', float('nan')):.4f}, "
          f"{d.get('last_two_w_z', float('nan')):.4f}), max stretch {d.get('last_stretch_max', float('nan')):.3f} | "
          f"first invalid {d['invalid_alpha']:g}: J {d['invalid_J']:.3f} at ({d['invalid_r']:.4f}, {d['invalid_z']:.4f}) | "
          f"max 2W/G at 12/14/16: {w}", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--h0", type=float, nargs="+", default=[1.0])
    ap.add_argument("--max-dofs", type=int, nargs="*", default=[12000, 25000, 50000, 100000])
    ap.add_argument("--max-refinements", type=int, default=30)
    ap.add_argument("--thresholds", nargs="*", default=["1.15/1.05"],
                    help="j_threshold/mark_threshold pairs, each run at --thresholds-dofs")
    ap.add_argument("--thresholds-dofs", type=int, default=50000)
    ap.add_argument("--mesh", default="{}", help="JSON overrides of fem.mesh for every run, e.g. '{\"film_layers\": 3}'")
    ap.add_argument("--element", choices=ELEMENTS, help="fem.element for every run (default: config.yaml's)")
    ap.add_argument("--order", type=int, help="fem.mesh.order (default: the element's own, else config.yaml's)")
    ap.add_argument("--json", help="append every run's entries to this file as JSON lines")
    args = ap.parse_args()
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())["fem"]
    cfg["mesh"] = {**cfg["mesh"], **json.loads(args.mesh)}
    if args.element:
        cfg["element"] = args.element
        if args.element in BUBBLE_ELEMENTS:
            cfg["mesh"]["order"] = BUBBLE_ELEMENTS[args.element][0]
    if args.order:
        cfg["mesh"]["order"] = args.order
    default = dataclasses.replace(adapt_from_config(cfg), max_refinements=args.max_refinements)
    runs = [(f"max_dofs {n}", dataclasses.replace(default, max_dofs=n)) for n in args.max_dofs]
    for pair in args.thresholds:
        j, m = (float(x) for x in pair.split("/"))
        runs.append((f"{j:g}/{m:g}, max_dofs {args.thresholds_dofs}",
                     dataclasses.replace(default, j_threshold=j, mark_threshold=m, max_dofs=args.thresholds_dofs)))
    print(f"fem.element: {cfg['element']}, condense {cfg.get('condense', True)}; fem.adapt: {default} "
          f"(max_dofs and thresholds per run); fem.mesh: {cfg['mesh']}")
    print("h0 | setting | stop, alpha_stop | dofs | refinements (alphas) | solver CPU | lambda(12 / 16 / 20) | "
          "last valid point: worst det F at (r, z), its element size; stretch, 2W/G there | largest 2W/G and "
          "stretch there | first invalid point | largest 2W/G at alpha 12 / 14 / 16")
    for h0 in args.h0:
        for label, adapt in runs:
            d = row(label, h0, *run(h0, cfg, adapt))
            print_row(d)
            if args.json:
                with open(args.json, "a") as f:
                    f.write(json.dumps(d) + "\n")


if __name__ == "__main__":
    main()
