"""Coverage of fit-drops' 95% interval on the synthetic drop set: many noisy realisations of the same FEM heights.

Draws N_SEEDS realisations (3% noise, seeds 1..N_SEEDS, make_synthetic_drops.noisy_rows) of the noise-free FEM
heights at G = 224 Pa and fits each against the FEM surface; prints the bias, the spread, the share within 3%
and the share of intervals covering 224 Pa. Usage: python benchmarks/coverage_drops.py [N_SEEDS [TRUTH.csv [drop ids]]] 
(the FEM family dataset: results/fem/lambda_alpha.nc, else the test copy of a default run's).
"""

import importlib.util
import sys
import time
import warnings
from pathlib import Path

import numpy as np

from rtgel import calibration, params

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("make_synthetic_drops", ROOT / "scripts/make_synthetic_drops.py")
synth = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(synth)

N_SEEDS = int(sys.argv[1]) if len(sys.argv) > 1 else 200
TRUTH = sys.argv[2] if len(sys.argv) > 2 else ROOT / "data" / synth.FEM_FILE
DROPS = sys.argv[3].split(",") if len(sys.argv) > 3 else None  # a subset of drop ids, e.g. Fig. 2's four
exp = params.Experiment(0.021, 1030.0, 0.0636, 400.0)
lc = exp.lc_m
FEM = ROOT / "results/fem/lambda_alpha.nc"
surface = calibration.FemSurface.from_file(FEM if FEM.is_file() else ROOT / "tests/data/calibration/lambda_alpha_default.nc")
truth = [r for r in synth.read_truth(TRUTH) if DROPS is None or r[0] in DROPS]
omega2 = np.array([r[1] for r in truth])
g_eff = params.acceleration_jump(exp.R_m, exp.omega1_rpm, omega2)
warnings.simplefilter("ignore")  # drops left out are counted below, not printed
G, cover, t0 = [], [], time.process_time()
for seed in range(1, N_SEEDS + 1):
    rows = synth.noisy_rows(truth, seed)
    h0 = np.array([r[2] for r in rows]) * 1e-3 / lc
    h = np.array([r[3] for r in rows]) * 1e-3 / lc
    drops = calibration.Drops("mc", np.array([r[0] for r in rows]), h0, h, 0.03 * h0, 0.03 * h, omega2)
    f = calibration.fit_drops(drops, surface, lc, exp.rho_kg_per_m3, g_eff)
    G.append(f.G_Pa)
    cover.append(f.G_low_Pa <= synth.G_PA <= f.G_high_Pa)
G = np.array(G)
rel = G / synth.G_PA - 1
print(f"{N_SEEDS} seeds: mean G {G.mean():.2f} Pa (bias {100 * rel.mean():+.2f}%), sd {100 * rel.std():.2f}%, "
      f"within 3%: {100 * np.mean(abs(rel) < 0.03):.1f}%, 95% interval covers 224 Pa: {100 * np.mean(cover):.1f}%; "
      f"{(time.process_time() - t0) / N_SEEDS * 1e3:.0f} ms CPU per fit")
