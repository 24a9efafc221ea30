"""Monte Carlo study of the robust hair fit (rtgel.stats.fit_alpha_tilde_robust) against the exact Eq. 4 fit
(rtgel.stats.fit_alpha_tilde): the four robustness checks of docs/physics.md, "Observed heights".

Samples are drawn from Eq. 4 with the paper's values (beta = 0.29, mu = 0.034, sigma = 0.36, cut at the
stability limit), alpha~ = 4.4, n = 500 hairs, mu and sigma held fixed in both fits. Draw r uses the
generator default_rng([SEED, r]), so any draw can be re-run alone. Per draw:

- clean: the exact and the robust fit (draws < N_CLEAN), for the RMSE ratio (check 3);
- outlier: one hair at 1.6 times the largest appended; the robust estimate's move from its clean value
  (check 1, draws < N_CLEAN) and its interval's coverage (check 4, all draws);
- noise: every height times (1 + 0.05 e), e ~ N(0, 1) (Gaussian relative error, not the model's
  log-normal one): bias (check 2) and coverage (check 4), all draws.

Then the timing of one fit with its interval at n = 1000, robust beside exact (CPU and wall-clock
seconds, the median of a few repeats). Single process; prints progress every 50 draws.

Run: python benchmarks/robust_fits.py [N_COVER] [N_CLEAN] [FLOOR]   (defaults 400, 200 and
stats.DEFAULT_ERROR_FLOOR; the full run takes about 10 minutes of CPU;
400 draws give a standard error of 1.1 % on a 95 % coverage, so 93-97 % is a +-2 standard-error band).
"""

from __future__ import annotations

import sys
import time

import numpy as np

from rtgel import stats

SEED = 20261214
TRUE_ALPHA, N_HAIRS, NOISE, OUTLIER = 4.4, 500, 0.05, 1.6


ERROR_FLOOR = stats.DEFAULT_ERROR_FLOOR


def _robust(y, transform):
    f = stats.fit_alpha_tilde_robust(y, transform, error_floor=ERROR_FLOOR)
    return f.alpha_tilde, f.ci_low, f.ci_high, f.measurement_error


def _exact(y):
    f = stats.fit_alpha_tilde(y, ks=False)
    return f.alpha_tilde, f.ci_low, f.ci_high, np.nan


def run_draws(n_cover, n_clean):
    """Arrays (draws x [estimate, low, high, sigma_m]) per case: clean/outlier/noise, robust/exact."""
    transform = stats.Eq3Transform()
    hairs = stats.HairDistribution(TRUE_ALPHA)
    out = {k: [] for k in ("clean_robust", "clean_exact", "outlier_robust", "outlier_exact", "noise_robust", "noise_exact")}
    t0 = time.time()
    for r in range(n_cover):
        rng = np.random.default_rng([SEED, r])
        y = hairs.rvs(N_HAIRS, rng)
        y_noise = y * (1.0 + NOISE * rng.standard_normal(y.size))
        y_out = np.append(y, OUTLIER * y.max())
        if r < n_clean:
            out["clean_robust"].append(_robust(y, transform))
            out["clean_exact"].append(_exact(y))
        out["outlier_robust"].append(_robust(y_out, transform))
        out["outlier_exact"].append(_exact(y_out))
        out["noise_robust"].append(_robust(y_noise, transform))
        out["noise_exact"].append(_exact(y_noise))
        if (r + 1) % 50 == 0 or r + 1 == n_cover:
            print(f"  {r + 1} draws, {time.time() - t0:.0f} s", flush=True)
            summarise({k: np.array(v) for k, v in out.items()}, partial=True)
    return {k: np.array(v) for k, v in out.items()}


def _coverage(a):
    hit = (a[:, 1] <= TRUE_ALPHA) & (a[:, 2] >= TRUE_ALPHA)
    p = hit.mean()
    return p, np.sqrt(p * (1 - p) / hit.size), hit.size


def summarise(res, partial=False):
    tag = "(partial) " if partial else ""
    n_clean = len(res["clean_robust"])
    rmse = {m: float(np.sqrt(np.mean((res[f"clean_{m}"][:, 0] - TRUE_ALPHA) ** 2))) for m in ("robust", "exact")}
    move = res["outlier_robust"][:n_clean, 0] / res["clean_robust"][:, 0] - 1.0
    move_exact = res["outlier_exact"][:n_clean, 0] / res["clean_exact"][:, 0] - 1.0
    print(f"{tag}(1) one hair at {OUTLIER}x the largest, {n_clean} draws: robust |move| max {100 * np.abs(move).max():.2f} %, "
          f"median {100 * np.median(np.abs(move)):.3f} %, share under 5 %: {np.mean(np.abs(move) < 0.05):.3f}; "
          f"exact: median move {100 * np.median(move_exact):+.1f} %")
    for m in ("robust", "exact"):
        e = res[f"noise_{m}"][:, 0]
        print(f"{tag}(2) {100 * NOISE:g} % relative noise, {e.size} draws, {m}: mean {e.mean():.4f}, bias {100 * (e.mean() / TRUE_ALPHA - 1):+.2f} % "
              f"(+- {100 * e.std(ddof=1) / np.sqrt(e.size) / TRUE_ALPHA:.2f} % se), rmse {np.sqrt(np.mean((e - TRUE_ALPHA) ** 2)):.4f}")
    e = res["clean_robust"][:, 0]
    ee = res["clean_exact"][:, 0]
    print(f"{tag}(3) clean, {n_clean} draws: rmse robust {rmse['robust']:.4f}, exact {rmse['exact']:.4f}, ratio {rmse['robust'] / rmse['exact']:.3f}; "
          f"bias robust {100 * (e.mean() / TRUE_ALPHA - 1):+.2f} %, exact {100 * (ee.mean() / TRUE_ALPHA - 1):+.2f} %; "
          f"sigma_m at the floor {ERROR_FLOOR} in {np.mean(res['clean_robust'][:, 3] <= ERROR_FLOOR * 1.001):.2f} of draws")
    for case in ("noise", "outlier", "clean"):
        for m in ("robust", "exact"):
            p, se, n = _coverage(res[f"{case}_{m}"])
            print(f"{tag}(4) coverage of the 95 % interval, {case}, {m}: {100 * p:.1f} % +- {100 * se:.1f} % ({n} draws)")
    sm = res["noise_robust"][:, 3]
    print(f"{tag}    noise: fitted sigma_m median {np.median(sm):.4f} (true relative error {NOISE})")


def timing(repeats=5):
    """Median CPU and wall seconds of one fit with its interval at n = 1000, robust and exact."""
    y = stats.HairDistribution(TRUE_ALPHA).rvs(1000, np.random.default_rng([SEED, 10**6]))
    transform = stats.Eq3Transform()
    rows = {}
    for name, fit in (("robust", lambda: stats.fit_alpha_tilde_robust(y, transform)), ("exact", lambda: stats.fit_alpha_tilde(y))):
        cpu, wall = [], []
        for _ in range(repeats):
            c0, w0 = time.process_time(), time.perf_counter()
            fit()
            cpu.append(time.process_time() - c0)
            wall.append(time.perf_counter() - w0)
        rows[name] = (float(np.median(cpu)), float(np.median(wall)))
    for name, (c, w) in rows.items():
        print(f"timing n = 1000, fit + 95 % interval, {name}: {c:.3f} s CPU, {w:.3f} s wall (median of {repeats})")
    return rows


def main(argv):
    global ERROR_FLOOR
    n_cover = int(argv[1]) if len(argv) > 1 else 400
    n_clean = int(argv[2]) if len(argv) > 2 else 200
    ERROR_FLOOR = float(argv[3]) if len(argv) > 3 else ERROR_FLOOR
    print(f"sigma_m floor {ERROR_FLOOR}, contamination w = {stats.DEFAULT_CONTAMINATION} (fixed)")
    timing()
    res = run_draws(n_cover, n_clean)
    print("final:")
    summarise(res)
    timing()


if __name__ == "__main__":
    main(sys.argv)
