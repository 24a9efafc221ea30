"""Time one alpha~ fit with its 95% profile-likelihood interval on n = 1000 hair heights (target < 0.2 s).

Run: python benchmarks/bench_fit.py. Prints the median and best of several repeats (the first call, which
also tabulates the edge-calibrated threshold once per process, is timed separately), plus the parts, for
the fixed fit (mu, sigma held) and for the joint fit of alpha~, mu, sigma with 754 initial drops (profile
likelihood: each evaluation re-fits mu, sigma to the pooled drops and inverted hairs).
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
    x = stats.TruncatedLogNormal().rvs(754, random_state=2)
    t = time.perf_counter()
    stats.fit_alpha_tilde(y)
    first = time.perf_counter() - t
    med, best = timed(lambda: stats.fit_alpha_tilde(y))
    med_noks, _ = timed(lambda: stats.fit_alpha_tilde(y, ks=False))
    med_ll, _ = timed(lambda: stats.hair_loglike(y, 6.3, stats.Eq3Transform(0.29), 0.034, 0.36), repeats=200)
    print(f"alpha~ fit + interval + KS, n = 1000: median {med * 1e3:.2f} ms, best {best * 1e3:.2f} ms (first call {first * 1e3:.1f} ms)")
    print(f"  without KS: median {med_noks * 1e3:.2f} ms; one log-likelihood evaluation {med_ll * 1e6:.0f} us")
    print(f"  target {TARGET_S * 1e3:.0f} ms: ratio median/target = {med / TARGET_S:.3f} -> {'OK' if med < TARGET_S else 'SLOW'}")
    jmed, jbest = timed(lambda: stats.fit_alpha_tilde_joint(y, x))
    jmed_noks, _ = timed(lambda: stats.fit_alpha_tilde_joint(y, x, ks=False))
    J = stats.JointLikelihood(y, x, stats.Eq3Transform(0.29))
    jmed_p, _ = timed(lambda: J.profile(6.3), repeats=200)
    print(f"joint alpha~, mu, sigma fit + profile interval + KS, n = 1000 hairs + 754 drops: median {jmed * 1e3:.2f} ms, best {jbest * 1e3:.2f} ms")
    print(f"  without KS: median {jmed_noks * 1e3:.2f} ms; one profile evaluation (inverse + mu, sigma Newton) {jmed_p * 1e6:.0f} us")
    print(f"  target {TARGET_S * 1e3:.0f} ms: ratio median/target = {jmed / TARGET_S:.3f} -> {'OK' if jmed < TARGET_S else 'SLOW'}")


if __name__ == "__main__":
    main()
