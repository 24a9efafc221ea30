"""Make the SYNTHETIC drop set data/synthetic_drops_fig2_pdms.csv: drops stretched by the FEM itself at G = 224 Pa.

Run by hand from the repository root (``python scripts/make_synthetic_drops.py``, about ten minutes on one
core); no workflow rule runs it, and the shipped config.yaml does not declare the set.

Fig. 2 conditions (config.yaml figures.stretching): experiment fig2_pdms (PDMS, R = 63.6 mm,
Omega1 = 400 rpm), speed steps 600-1600 rpm, G = 224 Pa. Drops h0/l_c: 22 from 0.55 to 2.1, the four of Fig. 2
(0.75, 1.25, 1.75, 2.1) among them and most between the FEM family's members, so that the fit also exercises
the interpolation in h0 (with Fig. 2's four drops alone, 3% noise gives G to 3.2% (sd), with these 22 to 1.5%:
benchmarks/coverage_drops.py). Each drop is run by rtgel.fem.figure_drops.stepped_drops (the
FEM stage's mesh and solver settings, single-threaded); its steady heights at the steps are the truth.

Noise: h0 measured once per drop and h once per step, each with an independent Gaussian error of 3% of
its value (seed SEED). The noise-free FEM heights go to data/synthetic_drops_fig2_pdms_fem.csv, so other
noisy realisations can be drawn from them with ``noisy_rows`` (tests/test_calibration.py and the coverage
check do that).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import yaml

G_PA = 224.0
REL_NOISE = 0.03
SEED = 20261214
H0_OVER_LC = [0.55, 0.6, 0.65, 0.75, 0.8, 0.9, 0.95, 1.0, 1.1, 1.15, 1.25, 1.3, 1.4, 1.5, 1.6, 1.7, 1.75, 1.85, 1.9, 2.0, 2.05, 2.1]
FEM_FILE = "synthetic_drops_fig2_pdms_fem.csv"
OUT_FILE = "synthetic_drops_fig2_pdms.csv"
ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config.yaml"


def experiment(cfg):
    """The fig2_pdms experiment with its melt's properties merged in (as the workflow does)."""
    exp = dict(cfg["experiments"]["fig2_pdms"])
    exp.update(cfg["melts"][exp["melt"]])
    return exp


def run_fem(cfg):
    """Noise-free rows (drop, omega2_rpm, h0_mm, h_mm) from the FEM runs of the drops."""
    from rtgel.fem.figure_drops import stepped_drops

    st = cfg["figures"]["stretching"]
    ds = stepped_drops(experiment(cfg), G_PA, st["omega_steps_rpm"], H0_OVER_LC, 2, cfg["fem"], cfg["shapes"], threads=1)
    steps = ds["omega_step_rpm"].values
    rows = []
    for j, h0 in enumerate(H0_OVER_LC):
        for w in steps:
            k = int(np.argmin(abs(ds["omega_rpm"].values - w)))
            if int(ds["status"].values[j, k]) != 0:
                raise RuntimeError(f"drop h0/l_c = {h0} did not converge at {w} rpm")
            rows.append((f"d{j + 1:02d}", float(w), float(ds["h0_mm"].values[j]), float(ds["h_mm"].values[j, k])))
    return rows


def noisy_rows(truth, seed, rel=REL_NOISE):
    """One noisy realisation: h0 measured once per drop (repeated on its rows), h once per row."""
    rng = np.random.default_rng(seed)
    h0_meas = {}
    out = []
    for drop, w, h0, h in truth:
        if drop not in h0_meas:
            h0_meas[drop] = h0 * (1.0 + rel * rng.standard_normal())
        out.append((drop, w, h0_meas[drop], h * (1.0 + rel * rng.standard_normal())))
    return out


def read_truth(path=ROOT / "data" / FEM_FILE):
    with open(path) as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    return [(r["drop"], float(r["omega2_rpm"]), float(r["h0_mm"]), float(r["h_mm"])) for r in csv.DictReader(lines)]


def write_rows(path, rows, comments):
    """The rows as CSV under `comments`, atomically (an interrupted run keeps the shipped file)."""
    from rtgel.datasets import atomic_path

    with atomic_path(path) as tmp, open(tmp, "w", newline="") as f:
        for c in comments:
            f.write(f"# {c}\n")
        w = csv.writer(f)
        w.writerow(["drop", "omega2_rpm", "h0_mm", "h_mm"])
        for d, om, h0, h in rows:
            w.writerow([d, f"{om:g}", f"{h0:.6f}", f"{h:.6f}"])


HEADER = [
    "SYNTHETIC data: not a measurement. Made by scripts/make_synthetic_drops.py with rtgel's FEM (rtgel.fem.figure_drops.stepped_drops).",
    f"Fig. 2 conditions: experiment fig2_pdms (PDMS, rho = 1030 kg/m^3, gamma = 0.021 N/m, R = 0.0636 m, Omega1 = 400 rpm), G = {G_PA:g} Pa.",
    f"Drops h0/l_c = {H0_OVER_LC}; speed steps 600-1600 rpm.",
]

if __name__ == "__main__":
    cfg = yaml.safe_load(open(CONFIG))
    truth = run_fem(cfg)
    write_rows(ROOT / "data" / FEM_FILE, truth, HEADER + ["Noise-free FEM heights (the truth of the noisy set)."])
    write_rows(ROOT / "data" / OUT_FILE, noisy_rows(truth, SEED), HEADER + [
        f"Noise: independent Gaussian, {100 * REL_NOISE:g}% of the value, h0 once per drop and h per step; seed {SEED}.",
        "Fit with: python -m rtgel fit-drops data/synthetic_drops_fig2_pdms.csv --rho 1030 --rel-err 0.03",
    ])
    print(f"wrote {FEM_FILE} and {OUT_FILE}: {len(truth)} rows")
