"""The homogeneous-stretch energy model of one drop and the map it induces on drop heights.

Paper Eq. 2: E = (G V0 / 2) (lambda^2 + 2/lambda - 3 - 2 beta alpha lambda), lambda = h / h0.
Setting dE/dlambda = 0 gives the cubic lambda^3 - beta alpha lambda^2 - 1 = 0 whose real root is
Eq. 3. Its second-order expansion is 1 + (beta/3) alpha + (beta^2/9) alpha^2 (docs/physics.md#second-order-expansion: the
converted text's "beta^2/32" is beta^2/3^2).

Fig. 4 / Eq. 4: every drop of height x = h0/l_c becomes a hair of height y = h/l_c = f(x) =
x lambda(alpha~ x). The inverse has a closed form too: x is the positive root of
x^3 + beta alpha~ y^2 x^2 - y^3 = 0; equivalently the stretch t = y / x of the drop that ends at
height y is the largest root of t^3 - k t - 1 = 0 with k = beta alpha~ y, which is what is solved
here (trigonometric or Cardano form, whichever is free of cancellation).

Everything is dimensionless (lengths in l_c or h0, energies in G V0). Only the product beta alpha
enters the stretch: hair heights alone cannot separate beta from alpha~ (docs/physics.md#identifiability).
"""

from __future__ import annotations

import numpy as np

#: The paper's value of the shape constant beta (Eq. 2, "beta ~ 0.29").
PAPER_BETA = 0.29

#: k^3 below which t^3 - k t - 1 = 0 has one real root (Cardano), above it three (trigonometric form).
_K3_SPLIT = 27.0 / 4.0


def _nonnegative(name, value):
    arr = np.asarray(value, dtype=float)
    if np.any(arr < 0) or np.any(~np.isfinite(arr)):
        raise ValueError(f"{name} must be finite and >= 0 (a speed-up stretches the drop), got {value!r}")
    return arr


def energy(lam, alpha, beta=PAPER_BETA):
    """Total energy of Eq. 2 in units of G V0: (lambda^2 + 2/lambda - 3 - 2 beta alpha lambda) / 2."""
    lam = np.asarray(lam, dtype=float)
    return 0.5 * (lam**2 + 2.0 / lam - 3.0 - 2.0 * beta * np.asarray(alpha, dtype=float) * lam)


def denergy_dlambda(lam, alpha, beta=PAPER_BETA):
    """dE/dlambda of Eq. 2 (units G V0): lambda - 1/lambda^2 - beta alpha; zero at the equilibrium."""
    lam = np.asarray(lam, dtype=float)
    return lam - 1.0 / lam**2 - beta * np.asarray(alpha, dtype=float)


def stretch(alpha, beta=PAPER_BETA):
    """Equilibrium stretch lambda(alpha) = h/h0 of Eq. 3, the real root of lambda^3 - b lambda^2 - 1 = 0.

    lambda = (b + g + b^2/g) / 3 with g^3 = b^3 + (3/2)(9 + sqrt(12 b^3 + 81)), b = beta alpha >= 0.
    All three terms are positive for b >= 0, so the form has no cancellation; for large b, g is
    evaluated as b (1 + r)^(1/3), r = (g^3 - b^3)/b^3, to keep b^3 from overflowing. Vectorised.
    No load gives no stretch exactly: lambda(0) = 1 is returned as such, not through the cube root,
    whose last bit depends on the processor and on numpy's code path (scalar or SIMD).
    """
    b = _nonnegative("beta * alpha", np.asarray(beta, dtype=float) * np.asarray(alpha, dtype=float))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        small = b < 1e3
        bs = np.where(small, b, 1.0)
        g_small = np.cbrt(bs**3 + 1.5 * (9.0 + np.sqrt(12.0 * bs**3 + 81.0)))
        bl = np.where(small, 1.0, b)
        # (g/b)^3 = 1 + r with r = 13.5/b^3 + 1.5 sqrt(12/b^3 + 81/b^6)
        r = 13.5 / bl**3 + 1.5 * np.sqrt(12.0 / bl**3 + 81.0 / bl**6)
        g_large = bl * np.cbrt(1.0 + r)
        g = np.where(small, g_small, g_large)
        lam = np.where(b == 0.0, 1.0, (b + g + b**2 / g) / 3.0)
    return lam[()] if lam.ndim == 0 else lam


def dstretch_dalpha(alpha, beta=PAPER_BETA):
    """d lambda / d alpha of Eq. 3, from the implicit cubic: beta lambda / (3 lambda - 2 beta alpha)."""
    alpha = np.asarray(alpha, dtype=float)
    lam = stretch(alpha, beta)
    return beta * lam / (3.0 * lam - 2.0 * beta * alpha)


def stretch_expansion(alpha, beta=PAPER_BETA):
    """Second-order expansion of Eq. 3 at small alpha: 1 + (beta/3) alpha + (beta^2/9) alpha^2."""
    b = np.asarray(beta, dtype=float) * np.asarray(alpha, dtype=float)
    return 1.0 + b / 3.0 + b**2 / 9.0


def hair_height(x, alpha_tilde, beta=PAPER_BETA):
    """The map of Eq. 4, y = h/l_c = f(x) = x lambda(alpha~ x) for a drop of height x = h0/l_c."""
    x = _nonnegative("h0/l_c", x)
    return x * stretch(alpha_tilde * x, beta)


def dhair_height_dx(x, alpha_tilde, beta=PAPER_BETA):
    """f'(x) = lambda + alpha~ x lambda'(alpha~ x): the forward map is strictly increasing."""
    x = np.asarray(x, dtype=float)
    a = alpha_tilde * x
    return stretch(a, beta) + a * dstretch_dalpha(a, beta)


def _largest_root_t3_minus_kt_minus_1(k):
    """Largest real root of t^3 - k t - 1 = 0 for k >= 0 (the stretch of the drop ending at y)."""
    k = np.asarray(k, dtype=float)
    one_root = k**3 <= _K3_SPLIT
    with np.errstate(divide="ignore", invalid="ignore"):
        # Cardano, written so the second cube root (a difference of nearly equal numbers) is k / (3u).
        kc = np.where(one_root, k, 0.0)
        u = np.cbrt(0.5 + np.sqrt(np.maximum(0.25 - kc**3 / 27.0, 0.0)))
        t_cardano = u + kc / (3.0 * u)
        # Three real roots: t = 2 sqrt(k/3) cos(acos(w)/3), w = (3/k)^(3/2) / 2 <= 1.
        kt = np.where(one_root, 1.0, k)
        w = np.clip(0.5 * (3.0 / kt) ** 1.5, -1.0, 1.0)
        t_trig = 2.0 * np.sqrt(kt / 3.0) * np.cos(np.arccos(w) / 3.0)
    # k = 0 (no load) has the root t = 1 exactly; the cube root would give it only up to its last bit.
    return np.where(k == 0.0, 1.0, np.where(one_root, t_cardano, t_trig))


def drop_height(y, alpha_tilde, beta=PAPER_BETA):
    """Inverse map x = f^{-1}(y): the initial height h0/l_c of the drop that became a hair of height y.

    The positive root of x^3 + beta alpha~ y^2 x^2 - y^3 = 0, computed as x = y / t with t the largest
    root of t^3 - beta alpha~ y t - 1 = 0 (t is that drop's stretch lambda).
    """
    y = _nonnegative("h/l_c", y)
    t = _largest_root_t3_minus_kt_minus_1(np.asarray(beta, float) * np.asarray(alpha_tilde, float) * y)
    x = y / t
    return x[()] if np.ndim(x) == 0 else x


def ddrop_height_dy(y, alpha_tilde, beta=PAPER_BETA, x=None):
    """dx/dy of the inverse map (the Jacobian of Eq. 4), by implicit differentiation of
    F(x, y) = x^3 + c y^2 x^2 - y^3 = 0, c = beta alpha~:  dx/dy = (3 y^2 - 2 c y x^2) / (3 x^2 + 2 c y^2 x).
    Pass x = drop_height(y, ...) to avoid recomputing it."""
    y = np.asarray(y, dtype=float)
    if x is None:
        x = drop_height(y, alpha_tilde, beta)
    c = np.asarray(beta, float) * np.asarray(alpha_tilde, float)
    return (3.0 * y**2 - 2.0 * c * y * x**2) / (3.0 * x**2 + 2.0 * c * y**2 * x)


def alpha_for_stretch(lam, beta=PAPER_BETA):
    """alpha at which Eq. 3 gives the stretch lam (>= 1): (lam^3 - 1) / (beta lam^2)."""
    lam = np.asarray(lam, dtype=float)
    return (lam**3 - 1.0) / (beta * lam**2)
