"""Time one alpha~ fit with its 95% profile-likelihood interval on n = 1000 hair heights (target < 0.2 s).

Run: python benchmarks/bench_fit.py. Prints the median and best of several repeats (the first call, which
also tabulates the edge-calibrated threshold once per process, is timed separately), plus the parts, for
the fixed fit (mu, sigma held) and for the joint fit of alpha~, mu, sigma with 754 initial drops (profile
likelihood: each evaluation re-fits mu, sigma to the pooled drops and inverted hairs); then the robust model's
fits (observed-height likelihood, docs/physics.md "Observed heights"; target < 0.5 s) beside the exact ones,
in CPU and wall-clock seconds (the wall time depends on what else runs on the machine).
"""

import time

import numpy as np

from rtgel import stats

TARGET_S = 0.2
ROBUST_TARGET_S = 0.5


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

    robust_beside_exact(y, x)


def timed_cpu(fn, repeats=5):
    """Median CPU and wall seconds of fn."""
    cpu, wall = [], []
    for _ in range(repeats):
        c, w = time.process_time(), time.perf_counter()
        fn()
        cpu.append(time.process_time() - c)
        wall.append(time.perf_counter() - w)
    return float(np.median(cpu)), float(np.median(wall))


def robust_beside_exact(y, x):
    """The robust fit with its Wilks interval beside the exact one, n = 1000 (fixed mu, sigma, and joint with the drops)."""
    cases = {
        "fixed": (lambda: stats.fit_alpha_tilde_robust(y), lambda: stats.fit_alpha_tilde(y)),
        "joint": (lambda: stats.fit_alpha_tilde_robust_joint(y, x), lambda: stats.fit_alpha_tilde_joint(y, x)),
    }
    for name, (robust, exact) in cases.items():
        (rc, rw), (ec, ew) = timed_cpu(robust), timed_cpu(exact)
        print(f"{name} fit + 95% interval, n = 1000: robust {rc:.3f} s CPU ({rw:.3f} s wall), exact {ec:.3f} s CPU ({ew:.3f} s wall); "
              f"robust target {ROBUST_TARGET_S:g} s CPU -> {'OK' if rc < ROBUST_TARGET_S else 'SLOW'}")


if __name__ == "__main__":
    main()
