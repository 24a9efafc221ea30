"""Young-Laplace pendant drops hanging from the film: the seed drops of the pattern (paper Eq. 5).

Lengths are in units of the capillary length l_c. The body force points from the film towards the
drop's tip. Two equivalent integrations of the Young-Laplace balance are provided:

* from the apex (the classical pendant-drop equations, one parameter: the apex curvature), stopping
  where the tangent is horizontal again; the height reached there is the drop height h0. This is
  the route used to build the family.
* from the foot, in the paper's own variables (Eq. 5 integrated once):
  theta' - cos(theta)/r = C - z, with z(0) = 0, theta(0) = -pi/2 and a constant C = h0 - kappa0 that
  is not zero (the film is not a flat free film). It is used to check the first route.

The family is one-parameter in h0. The drop volume V(h0) has a maximum near h0 = 2.15: drops
larger than that drip (the paper: "drops can grow up to h0 = 2.15 l_c before dripping"), so the
stable family ends at that fold, which is located numerically here.

Profiles are returned from the tip (s = 0, r = 0, z = h0) to the foot (r = r_foot, z = 0), with z the
height above the film surface.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

#: Arc length at which the apex series hands over to the ODE solver (the ODE is singular at r = 0).
_S_START = 1e-6

#: Bracket of the Laplace-pressure parameter kappa0 (the sum of the apex curvatures, 2/b) over which
#: the stable branch is searched. The volume maximum lies well inside it.
_KAPPA0_MAX_SEARCH = 4.0

#: Tolerances used where the caller does not say.
DEFAULT_RTOL = 1e-10


@dataclass(frozen=True)
class PendantDrop:
    """One axisymmetric seed drop (lengths in l_c).

    s, r, z: the profile from the tip (s = 0) to the foot, z the height above the film.
    h0: drop height; r_foot: foot radius; volume: volume below the film plane; z_centroid: height of
    the centroid of that volume above the film; kappa0: Laplace pressure at the apex in units of
    gamma / l_c, i.e. the sum of the two principal curvatures there (2/b, b the apex radius).
    """

    h0: float
    kappa0: float
    r_foot: float
    volume: float
    z_centroid: float
    arc_length: float
    s: np.ndarray
    r: np.ndarray
    z: np.ndarray

    @property
    def beta(self) -> float:
        """beta = z_c / h0 (paper Eq. 2): the potential energy of an affine stretch z -> lambda z is
        -rho g_eff V0 z_c lambda. The centroid is that of the drop above the film plane (film excluded)."""
        return self.z_centroid / self.h0

    @property
    def apex_curvature(self) -> float:
        """Curvature 1/b of the profile at the tip (1/l_c)."""
        return 0.5 * self.kappa0

    @property
    def film_pressure_constant(self) -> float:
        """The constant C = h0 - kappa0 of Eq. 5 integrated once (theta' - cos(theta)/r = C - z)."""
        return self.h0 - self.kappa0


def _apex_rhs(kappa0):
    """Right-hand side in the arc length s from the apex, for (r, y, phi, V, M).

    y is the height above the apex (towards the film), phi the angle of the tangent with the
    horizontal. Young-Laplace: dphi/ds + sin(phi)/r = kappa0 - y. V and M accumulate the volume
    below the current level and its first moment in y (for the centroid).
    """

    def rhs(s, u):
        r, y, phi = u[0], u[1], u[2]
        sin_phi = np.sin(phi)
        return [
            np.cos(phi),
            sin_phi,
            kappa0 - y - sin_phi / r,
            np.pi * r * r * sin_phi,
            np.pi * r * r * y * sin_phi,
        ]

    return rhs


def _apex_start(kappa0, s0=_S_START):
    """State at a small arc length s0 from the series of the profile at the apex (curvature kappa0/2)."""
    c = 0.5 * kappa0
    r = s0 - c * c * s0**3 / 6.0
    y = 0.5 * c * s0**2
    phi = c * s0
    return [r, y, phi, np.pi * c * s0**4 / 4.0, np.pi * c * c * s0**6 / 12.0]


def _foot_event(s, u):
    return u[2]


_foot_event.terminal = True
_foot_event.direction = -1.0


def _integrate_from_apex(kappa0, rtol=DEFAULT_RTOL, dense=False):
    if not kappa0 > 0:
        raise ValueError(f"the apex curvature parameter kappa0 must be positive, got {kappa0!r}")
    # The tangent comes back to horizontal after roughly one Bessel half period (3.83 l_c for a
    # flat drop); 60 l_c of arc is far beyond any drop of the stable family.
    sol = solve_ivp(
        _apex_rhs(kappa0),
        (_S_START, 60.0),
        _apex_start(kappa0),
        method="DOP853",
        rtol=rtol,
        atol=rtol * 1e-2,
        events=_foot_event,
        dense_output=dense,
    )
    if sol.status != 1 or len(sol.t_events[0]) == 0:
        raise RuntimeError(f"the drop profile for kappa0 = {kappa0} never returned to a horizontal tangent")
    return sol


def _foot_state(kappa0, rtol=DEFAULT_RTOL):
    sol = _integrate_from_apex(kappa0, rtol)
    return sol.t_events[0][0], sol.y_events[0][0]


def height_and_volume(kappa0: float, rtol: float = DEFAULT_RTOL) -> tuple[float, float]:
    """Drop height h0 and volume V for a given apex pressure parameter kappa0 (lengths in l_c)."""
    _, u = _foot_state(kappa0, rtol)
    return float(u[1]), float(u[3])


@dataclass(frozen=True)
class StabilityLimit:
    """The fold of the stable family: the drop of largest volume (lengths in l_c)."""

    kappa0: float
    h0: float
    volume: float


@lru_cache(maxsize=8)
def stability_limit(rtol: float = DEFAULT_RTOL) -> StabilityLimit:
    """Locate the volume maximum of the family, the largest drop that does not drip.

    The family is parameterised by kappa0, along which h0 grows monotonically; V(kappa0) rises to a
    single maximum and falls on the unstable branch beyond it.
    """
    kappas = np.linspace(0.05, _KAPPA0_MAX_SEARCH, 80)
    volumes = np.array([height_and_volume(k, rtol)[1] for k in kappas])
    i = int(np.argmax(volumes))
    if i == 0 or i == len(kappas) - 1:
        raise RuntimeError("the volume maximum of the pendant-drop family lies outside the search bracket")
    res = minimize_scalar(
        lambda k: -height_and_volume(k, rtol)[1],
        bracket=(kappas[i - 1], kappas[i], kappas[i + 1]),
        tol=1e-10,
    )
    h0, volume = height_and_volume(float(res.x), rtol)
    return StabilityLimit(kappa0=float(res.x), h0=h0, volume=volume)


def pendant_drop(h0: float, n_points: int = 201, rtol: float = DEFAULT_RTOL) -> PendantDrop:
    """The stable pendant drop of height h0 (in l_c), its profile resampled to n_points.

    Raises ValueError for h0 <= 0 or past the stability limit (the volume maximum near 2.15).
    """
    h0 = float(h0)
    if not np.isfinite(h0) or h0 <= 0:
        raise ValueError(f"the drop height h0/l_c must be positive, got {h0!r}")
    if n_points < 3:
        raise ValueError(f"a profile needs at least 3 points, got n_points = {n_points}")
    limit = stability_limit(rtol)
    if h0 > limit.h0 * (1 + 1e-12):
        raise ValueError(
            f"h0/l_c = {h0} lies beyond the stability limit h0/l_c = {limit.h0:.4f} "
            "(the volume maximum of the pendant-drop family): such drops drip"
        )
    if h0 >= limit.h0:
        kappa0 = limit.kappa0
    else:
        kappa0 = brentq(
            lambda k: height_and_volume(k, rtol)[0] - h0,
            1e-9,
            limit.kappa0,
            xtol=1e-14,
            rtol=4 * np.finfo(float).eps,
        )
    return _drop_for_kappa0(kappa0, n_points, rtol)


def _drop_for_kappa0(kappa0, n_points, rtol):
    sol = _integrate_from_apex(kappa0, rtol, dense=True)
    s_foot = float(sol.t_events[0][0])
    r_f, h0, _, volume, moment = sol.y_events[0][0]
    s = np.linspace(0.0, s_foot, n_points)
    u = sol.sol(np.clip(s, _S_START, s_foot))
    r = u[0].copy()
    r[0] = 0.0
    y = u[1].copy()
    y[0] = 0.0
    return PendantDrop(
        h0=float(h0),
        kappa0=float(kappa0),
        r_foot=float(r_f),
        volume=float(volume),
        z_centroid=float(h0 - moment / volume),
        arc_length=s_foot,
        s=s,
        r=r,
        z=h0 - y,
    )


def family(h0_values, n_points: int = 201, rtol: float = DEFAULT_RTOL) -> list[PendantDrop]:
    """The drops of the given heights (l_c), each on the stable branch."""
    return [pendant_drop(h, n_points, rtol) for h in h0_values]


def integrate_from_foot(r_foot: float, C: float, s_end: float, n_points: int = 201, rtol: float = DEFAULT_RTOL):
    """Integrate the paper's Eq. 5 from the foot, in its own variables.

    theta is the angle of the tangent with the vertical, s the arc length from the foot:
    dtheta/ds = C - z + cos(theta)/r, dz/ds = cos(theta), dr/ds = sin(theta), with z(0) = 0,
    theta(0) = -pi/2, r(0) = r_foot. A drop of the family satisfies r(s_f) = 0, theta(s_f) = -pi/2,
    z(s_f) = h0; the ODE is singular there, so stop short of s_f.
    Returns (s, r, z, theta) on n_points between 0 and s_end.
    """

    def rhs(s, u):
        r, z, theta = u
        return [np.sin(theta), np.cos(theta), C - z + np.cos(theta) / r]

    s = np.linspace(0.0, s_end, n_points)
    sol = solve_ivp(rhs, (0.0, s_end), [r_foot, 0.0, -np.pi / 2], method="DOP853", rtol=rtol, atol=rtol * 1e-2, t_eval=s)
    if sol.status != 0:
        raise RuntimeError(f"integration of Eq. 5 from the foot failed: {sol.message}")
    return sol.t, sol.y[0], sol.y[1], sol.y[2]


#: Definition of beta written into the dataset (docs/physics.md#beta: which definition is used must be stated).
BETA_DEFINITION = "beta = z_c / h0, z_c the centroid height above the film plane of the drop volume below it (film excluded)"


def family_dataset(drops, limit: StabilityLimit | None = None):
    """The family as an xarray Dataset over h0_over_lc: profiles (tip to foot) and scalars, in l_c."""
    import xarray as xr

    h0 = np.array([d.h0 for d in drops])
    order = np.argsort(h0)
    drops = [drops[i] for i in order]
    n = len(drops[0].s)
    if any(len(d.s) != n for d in drops):
        raise ValueError("all profiles of a family must have the same number of points")
    L = "the capillary length l_c"

    def scalar(attr, units, long_name):
        return ("h0_over_lc", np.array([getattr(d, attr) for d in drops]), {"units": "1", "long_name": long_name, **({"comment": f"in units of {units}"} if units != "1" else {})})

    def profile(attr, long_name):
        return (("h0_over_lc", "point"), np.stack([getattr(d, attr) for d in drops]), {"units": "1", "comment": f"in units of {L}", "long_name": long_name})

    ds = xr.Dataset(
        {
            "s": profile("s", "arc length of the profile from the tip"),
            "r": profile("r", "radial coordinate of the profile"),
            "z": profile("z", "height of the profile above the film surface"),
            "volume": scalar("volume", "l_c^3", "drop volume below the film plane"),
            "r_foot": scalar("r_foot", L, "foot radius, where the tangent is horizontal again"),
            "z_centroid": scalar("z_centroid", L, "centroid height of the drop above the film"),
            "beta": scalar("beta", "1", "beta = z_c / h0 (paper Eq. 2)"),
            "kappa0": scalar("kappa0", "gamma/l_c", "Laplace pressure at the tip, 2/b, in gamma/l_c"),
            "apex_curvature": scalar("apex_curvature", "1/l_c", "curvature 1/b of the profile at the tip"),
            "arc_length": scalar("arc_length", L, "arc length from tip to foot"),
        },
        coords={
            "h0_over_lc": ("h0_over_lc", np.array([d.h0 for d in drops]), {"units": "1", "long_name": "drop height h0 / l_c"}),
            "point": ("point", np.arange(n), {"units": "1", "long_name": "profile point, tip (0) to foot"}),
        },
        attrs={"title": "Family of pendant seed drops on the film (paper Eq. 5)", "source": "Young-Laplace pendant-drop equations integrated from the apex (scipy DOP853)",
               "beta_definition": BETA_DEFINITION, "length_unit": "capillary length l_c"},
    )
    if limit is not None:
        ds.attrs.update(
            stability_limit_h0_over_lc=limit.h0,
            stability_limit_volume=limit.volume,
            stability_limit_kappa0=limit.kappa0,
        )
    return ds


def select_shape(shapes, key):
    """The profile (r, z, h0, beta) of one job key in the shapes dataset (family_dataset)."""
    h_all = shapes["h0_over_lc"].values
    if key == "limit":
        if "stability_limit_h0_over_lc" not in shapes.attrs:
            raise KeyError("the shapes dataset does not record the stability limit")
        target = float(shapes.attrs["stability_limit_h0_over_lc"])
    elif key.startswith("h"):
        target = float(key[1:])
    else:
        raise KeyError(f"unknown shape key {key!r} (expected h<h0/l_c> or limit)")
    k = int(np.argmin(abs(h_all - target)))
    if abs(h_all[k] - target) > 1e-6 * max(1.0, target):
        raise KeyError(f"no drop with h0/l_c = {target} in the shapes dataset (it has {h_all.tolist()})")
    ds = shapes.isel(h0_over_lc=k)
    r, z = ds["r"].values, ds["z"].values
    good = np.isfinite(r) & np.isfinite(z)
    return r[good], z[good], float(h_all[k]), float(ds["beta"])
