"""FEM runs of a few given drops at the loads of one experiment, for Figs. 1A and 2B-C.

The family run of the FEM stage (rule fem, results/fem/lambda_alpha.nc) covers the shape family on one
alpha grid and saves deformed fields at a few fixed alphas. Figs. 1A and 2 need deformed shapes at
the alphas of a given experiment instead: alpha = rho g_eff h0 / G (Eq. 1) depends on the drop, on
the speeds and on G. These functions turn the process parameters into those alphas and run
rtgel.fem.curves.solve_drop for each drop, with the FEM stage's mesh and solver settings.

Lengths in l_c, stresses in G inside the datasets (as in the FEM stage); millimetres and rpm are
added as separate variables for the figures.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .. import params, pendant
from ..config import solve_drop_settings
from .curves import declare_padding, solve_drop


def alpha_at_speed(exp, omega_rpm, G_Pa, h0_over_lc):
    """alpha = rho R (Omega^2 - Omega1^2) h0 / G (Eq. 1) of a drop h0/l_c at the speed Omega (rpm)."""
    lc, rho = params.Experiment.from_mapping(exp).lc_m, float(exp["rho_kg_per_m3"])
    w = np.asarray(omega_rpm, float)
    # R (Omega^2 - Omega1^2), zero at Omega1 itself (params.acceleration_jump asks for a speed-up)
    g = float(exp["R_m"]) * (params.rpm_to_rad_per_s(w) ** 2 - params.rpm_to_rad_per_s(float(exp["omega1_rpm"])) ** 2)
    return rho * g * float(h0_over_lc) * lc / float(G_Pa)


def _run(h0, alphas, save, fem_cfg, shapes_cfg, threads):
    drop = pendant.pendant_drop(h0, n_points=shapes_cfg["n_profile_points"], rtol=shapes_cfg["rtol"])
    ds = solve_drop(drop.r, drop.z, alphas, save, threads=threads, **solve_drop_settings(fem_cfg, adapt=False))
    ds = ds.rename({"alpha": "load", "alpha_saved": "saved"})
    ds["alpha"] = ("load", ds["load"].values, {"units": "1", "long_name": "alpha = rho g_eff h0 / G (Eq. 1)"})
    ds["alpha_saved"] = ("saved", ds["saved"].values, {"units": "1", "long_name": "alpha at which fields are saved"})
    ds = ds.assign_coords(
        load=("load", np.arange(ds.sizes["load"]), {"units": "1", "long_name": "load step index"}),
        saved=("saved", np.arange(ds.sizes["saved"]), {"units": "1", "long_name": "saved load index"}),
    )
    ds["profile_r"] = ("profile_point", drop.r, {"units": "1", "comment": "in units of the capillary length l_c", "long_name": "seed-drop profile r, tip to foot (Eq. 5)"})
    ds["profile_z"] = ("profile_point", drop.z, {"units": "1", "comment": "in units of the capillary length l_c", "long_name": "seed-drop profile z above the film, tip to foot (Eq. 5)"})
    ds["message"] = ((), ds.attrs.pop("message"), {"units": "1", "long_name": "how the continuation ended"})
    ds["beta"] = ((), drop.beta, {"units": "1", "long_name": "beta = z_c / h0 of the seed drop (Eq. 2)"})
    return ds


def _stack(runs, h0s):
    """One dataset over h0_over_lc from per-drop runs; meshes padded (NaN, triangles -1)."""
    runs = [r.assign_coords(profile_point=("profile_point", np.arange(r.sizes["profile_point"]), {"units": "1", "long_name": "seed-drop profile point, tip to foot"})) for r in runs]
    out = xr.concat(runs, dim="h0_over_lc", join="outer", fill_value={"triangles": -1}, combine_attrs="drop_conflicts", data_vars="all", coords="minimal", compat="override")
    out = out.assign_coords(h0_over_lc=("h0_over_lc", np.asarray(h0s, float), {"units": "1", "long_name": "seed-drop height h0/l_c"}))
    out["triangles"] = out["triangles"].fillna(-1).astype(np.int32)
    out["message"] = out["message"].astype(str)
    if out.sizes.get("refinement") == 0:  # these runs refine no mesh; an empty dimension would be unlimited (netCDF)
        out = out.drop_dims("refinement")
    return declare_padding(out)


def stepped_drops(exp, G_Pa, omega_steps_rpm, h0_over_lc, n_omega, fem_cfg, shapes_cfg, threads=1):
    """Fig. 2B-C: drops stretched by successive speed steps Omega1 -> Omega_1st step -> ... (PDMS, G given).

    Each drop is followed along a common speed grid (n_omega speeds from Omega1 to the last step,
    plus the steps themselves); its deformed fields are saved at every step. Steady states only: the
    reference is the stress-free drop at Omega1 and the load at speed Omega is alpha(Omega) (Eq. 1).
    """
    steps = np.asarray(sorted(float(w) for w in omega_steps_rpm))
    w1 = float(exp["omega1_rpm"])
    if steps[0] <= w1:
        raise ValueError(f"the speed steps must exceed omega1_rpm = {w1} rpm, got {steps.tolist()}")
    grid = np.unique(np.round(np.concatenate([[w1], np.linspace(w1, steps[-1], n_omega), steps]), 9))
    runs = []
    for h0 in h0_over_lc:
        alphas = alpha_at_speed(exp, grid, G_Pa, h0)
        alphas[0] = 0.0
        save = alpha_at_speed(exp, steps, G_Pa, h0)
        runs.append(_run(h0, alphas, save, fem_cfg, shapes_cfg, threads))
    ds = _stack(runs, h0_over_lc)
    lc = params.Experiment.from_mapping(exp).lc_m
    ds = ds.assign_coords(omega_rpm=("load", grid, {"units": "rpm", "long_name": "cylinder speed Omega"}))
    ds["omega_step_rpm"] = ("saved", steps, {"units": "rpm", "long_name": "speed of each acceleration step"})
    ds["h_mm"] = (ds["stretch"] * ds["h0_over_lc"] * lc * 1e3).assign_attrs(units="mm", long_name="steady drop height h = lambda h0")
    ds["h0_mm"] = (ds["h0_over_lc"] * lc * 1e3).assign_attrs(units="mm", long_name="seed-drop height h0")
    ds.attrs.update(_experiment_attrs(exp, lc, G_Pa))
    ds.attrs["title"] = "Axisymmetric FEM of seed drops stretched by successive speed steps (paper Fig. 2B-C)"
    return ds


def stretched_drops(exp, G_Pa, h0_over_lc, n_load, fem_cfg, shapes_cfg, threads=1):
    """Fig. 1A: drops stretched by one jump Omega1 -> Omega2, saved at the final load."""
    experiment = params.Experiment.from_mapping(exp)
    lc = experiment.lc_m
    runs = []
    for h0 in h0_over_lc:
        a = float(alpha_at_speed(exp, exp["omega2_rpm"], G_Pa, h0))
        alphas = np.linspace(0.0, a, n_load)
        runs.append(_run(h0, alphas, [alphas[-1]], fem_cfg, shapes_cfg, threads))
    ds = _stack(runs, h0_over_lc)
    ds["h_mm"] = (ds["stretch"] * ds["h0_over_lc"] * lc * 1e3).assign_attrs(units="mm", long_name="drop height h = lambda h0")
    ds["h0_mm"] = (ds["h0_over_lc"] * lc * 1e3).assign_attrs(units="mm", long_name="seed-drop height h0")
    ds.attrs.update(_experiment_attrs(exp, lc, G_Pa))
    ds.attrs["omega2_rpm"] = float(exp["omega2_rpm"])
    ds.attrs["alpha_tilde"] = experiment.alpha_tilde(G_Pa)
    ds.attrs["title"] = "Axisymmetric FEM of seed drops stretched by one speed jump into hairs (paper Fig. 1A)"
    return ds


def _experiment_attrs(exp, lc, G_Pa):
    return {
        "melt": str(exp.get("melt", "")),
        "R_m": float(exp["R_m"]),
        "omega1_rpm": float(exp["omega1_rpm"]),
        "rho_kg_per_m3": float(exp["rho_kg_per_m3"]),
        "gamma_N_per_m": float(exp["gamma_N_per_m"]),
        "lc_m": lc,
        "G_Pa": float(G_Pa),
    }
