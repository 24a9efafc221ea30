"""How far Eq. 3 can be trusted for G, on a denser grid and more seeds than the workflow's study.

Reads a finished run's results/ (shapes, beta, lambda_alpha), runs rtgel.eq3_bias with the workflow's
fit settings from config.yaml and the sizes given here, and prints per n and alpha~ the mean and sd of
G_fit/G_true over seeds for Eq. 3 and the FEM surface, the coverage of the intervals, the crossings of
+-5% and +-10%, and the CPU time.

    OPENBLAS_NUM_THREADS=1 python benchmarks/eq3_bias.py --n 380 3040 --n-alpha 9 --seeds 10 [--out eq3_bias_dense.nc]
"""

import argparse
import time

import numpy as np
import yaml

from rtgel import stats
from rtgel.datasets import read_dataset, write_dataset
from rtgel.eq3_bias import FITS, BiasStudy, eq3_bias, study_options


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="results")
    ap.add_argument("--n", type=int, nargs="+", default=[380, 3040])
    ap.add_argument("--n-alpha", type=int, default=9)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--beta-source", choices=["shapes", "fem", "value"], default=None, help="override fit.beta_source")
    ap.add_argument("--model", choices=["robust", "exact"], default=None, help="override fit.model")
    ap.add_argument("--truth", choices=["fem", "eq3"], default="fem", help="draw the hairs from the FEM surface (the study) or from Eq. 3 with the fits' beta (its reference)")
    ap.add_argument("--out", default=None, help="also write the dataset here")
    args = ap.parse_args()
    with open("config.yaml") as f:
        cfg = yaml.safe_load(f)
    r = args.results
    for key, value in (("beta_source", args.beta_source), ("model", args.model)):
        if value is not None:
            cfg["fit"][key] = value
    study = BiasStudy(tuple(args.n), args.n_alpha, cfg["eq3_bias"]["alpha_tilde_min"], args.seeds, cfg["eq3_bias"]["seed"])
    t0 = time.process_time()
    options = study_options(cfg["synthetic"], cfg["fit"], read_dataset(f"{r}/shapes/shapes.nc"), read_dataset(f"{r}/fits/beta.nc"))
    truth = stats.Eq3Transform(options["beta"]) if args.truth == "eq3" else None
    ds = eq3_bias(read_dataset(f"{r}/fem/lambda_alpha.nc"), study, truth=truth, **options)
    cpu = time.process_time() - t0
    print(f"{len(args.n) * args.n_alpha * args.seeds} patterns, CPU {cpu:.1f} s ({cpu / (len(args.n) * args.n_alpha * args.seeds):.2f} s each); "
          f"hairs drawn with {ds.attrs['truth_transform']}, model {ds.attrs['model']}, beta {ds.attrs['beta']:.4f} ({ds.attrs['beta_source']}), surface end alpha~ = {ds.attrs['alpha_tilde_end']:.3f}")
    print("| n | alpha~ | " + " | ".join(f"{k}: G_fit/G_true mean ± sd, coverage" for k in FITS) + " |")
    print("|---|---|" + "---|" * len(FITS))
    for i, n in enumerate(ds.n_hairs.values):
        for j, a in enumerate(ds.alpha_tilde.values):
            cells = [f"{float(ds[f'G_fit_over_G_true_{k}_mean'][i, j]):.3f} ± {float(ds[f'G_fit_over_G_true_{k}_sd'][i, j]):.3f}, "
                     f"{float(ds[f'coverage_{k}'][i, j]):.2f} ({int(ds[f'n_fitted_{k}'][i, j])} fits)" for k in FITS]
            print(f"| {n} | {a:.3f} | " + " | ".join(cells) + " |")
    print(ds.attrs["eq3_trust"])
    if args.out:
        write_dataset(ds, args.out, rule="benchmark eq3_bias")


if __name__ == "__main__":
    np.set_printoptions(precision=4)
    main()
