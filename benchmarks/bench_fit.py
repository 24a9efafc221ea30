"""Time one alpha~ fit with its 95% profile-likelihood interval on n = 1000 hair heights (target < 0.2 s).

Run: python benchmarks/bench_fit.py. Prints the median and best of several repeats (the first call, which
also tabulates the edge-calibrated threshold once per process, is timed separately), plus the parts.
"""

import time

import numpy as np

from rtgel import stats

TARGET_S = 0.2


def timed(fn, repeats=15):
    ts = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return np.median(ts), min(ts)


def main():
    y = stats.HairDistribution(6.36).rvs(1000, random_state=1)
    t = time.perf_counter()
    stats.fit_alpha_tilde(y)
    first = time.perf_counter() - t
    med, best = timed(lambda: stats.fit_alpha_tilde(y))
    med_noks, _ = timed(lambda: stats.fit_alpha_tilde(y, ks=False))
    med_ll, _ = timed(lambda: stats.hair_loglike(y, 6.3, stats.Eq3Transform(0.29), 0.034, 0.36), repeats=200)
    print(f"alpha~ fit + interval + KS, n = 1000: median {med * 1e3:.2f} ms, best {best * 1e3:.2f} ms (first call {first * 1e3:.1f} ms)")
    print(f"  without KS: median {med_noks * 1e3:.2f} ms; one log-likelihood evaluation {med_ll * 1e6:.0f} us")
    print(f"  target {TARGET_S * 1e3:.0f} ms: ratio median/target = {med / TARGET_S:.3f} -> {'OK' if med < TARGET_S else 'SLOW'}")


if __name__ == "__main__":
    main()
