"""The FEM against the elastic Rayleigh–Taylor threshold of a flat layer (rtgel.fem.flat_layer,
`python -m rtgel fem-threshold`; docs/physics.md#flat-layer-threshold).

The reference is the closed form of Mora, Phou, Fromental & Pomeau (PRL 2014), alpha*(kH) =
2kH (1 + 2k^2H^2 + cosh 2kH) / (sinh 2kH - 2kH), minimised over the cell's modes k_n = j_{1,n} / Rc:
independent of the FEM. Coarse P2/P1 meshes (maxh = H/4) agree to < 0.1%; the tolerance is 1%.
"""

import json
import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from scipy.special import jn_zeros

from rtgel.cli import main
from rtgel.fem import flat_layer

COARSE = 0.25  # maxh in units of H: a few hundred dofs, about a second per threshold


def test_formula_minimum_is_the_published_one():
    """Reference: PRL 2014 gives the minimum 6.2229 at kH = 2.1195."""
    best = minimize_scalar(lambda x: float(flat_layer.alpha_star(x)), bracket=(1.5, 2.1, 3.0), tol=1e-10)
    assert best.fun == pytest.approx(6.2229, abs=1e-4)
    assert best.x == pytest.approx(2.1195, abs=1e-4)


def test_formula_for_short_waves_tends_to_2kH():
    """Reference: the closed form's limit 2kH for kH >> 1, where cosh and sinh overflow doubles."""
    assert flat_layer.alpha_star(1000.0) == pytest.approx(2000.0, rel=1e-12)
    assert flat_layer.alpha_star(20.0) == pytest.approx(40.0, rel=1e-12)


def test_cell_formula_is_the_minimum_over_the_cell_modes():
    """Reference: alpha* at k_n H = X j_{1,n} / j_{1,1} by hand; for X = 1 the harmonic n = 2 goes first."""
    j = jn_zeros(1, 3)
    by_hand = [float(flat_layer.alpha_star(j[n] / j[0])) for n in range(3)]
    assert by_hand[1] < min(by_hand[0], by_hand[2])
    assert flat_layer.alpha_formula(1.0) == (pytest.approx(by_hand[1], rel=1e-12), 2)
    assert flat_layer.alpha_formula(2.12) == (pytest.approx(float(flat_layer.alpha_star(2.12)), rel=1e-12), 1)
    assert math.isclose(flat_layer.cell_radius(2.12) * 2.12, j[0])


@pytest.mark.parametrize("X, mode", [(1.0, 2), (2.12, 1), (4.0, 1)])
def test_fem_threshold_matches_the_formula(X, mode):
    """Reference: the formula's min over n of alpha*(k_n H) and its n (X = 1: the harmonic n = 2,
    alpha* = 6.3035, ahead of n = 3 at 6.4408 and n = 1 at 8.3132), within 1%."""
    r = flat_layer.fem_threshold(X, maxh=COARSE, rtol=1e-4)
    assert r.mode_formula == mode
    assert abs(r.relative_error) < 0.01
    assert r.mode == mode and r.mode_purity > 0.95
    # the base state is the trivial one, reached by Newton in one iteration
    assert r.max_newton_iterations <= 2 and r.max_base_u_L2 < 1e-8 and r.max_base_p_error_L2 < 1e-8
    # every inertia count of the search equals the number of modes the formula calls unstable there
    assert flat_layer.unexplained_counts(X, r.counts) == []


def test_cli_json_has_the_threshold_and_the_mesh(capsys):
    """Reference: the formula at X = 2.12 (mode 1) and the issue's JSON keys."""
    assert main(["fem-threshold", "--kH", "2.12", "--maxh", "0.4", "--rtol", "1e-4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"alpha_critical", "mode", "alpha_formula", "relative_error", "mesh"} <= set(out)
    assert {"maxh", "elements", "dofs", "order"} <= set(out["mesh"])
    assert out["alpha_formula"] == pytest.approx(float(flat_layer.alpha_star(2.12)), rel=1e-12)
    assert out["mode"] == 1
    assert out["alpha_critical"] == pytest.approx(out["alpha_formula"], rel=0.01)


def test_cli_text_names_both_values(capsys):
    """Reference: the same run as text names alpha_critical, alpha_formula and the mesh."""
    assert main(["fem-threshold", "--kH", "4", "--maxh", "0.4", "--rtol", "1e-3"]) == 0
    text = capsys.readouterr().out
    assert "alpha_critical" in text and "alpha_formula" in text and "dofs" in text


@pytest.mark.parametrize("argv, option", [
    (["--kH", "0"], "--kH"), (["--kH", "-1"], "--kH"), (["--kH", "nan"], "--kH"), (["--kH", "inf"], "--kH"),
    (["--kH", "2", "--maxh", "0"], "--maxh"), (["--kH", "2", "--maxh", "nan"], "--maxh"),
])
def test_cli_rejects_bad_options(argv, option, capsys):
    """Reference: the CLI's contract, exit 2 with a message naming the option, before any FEM."""
    assert main(["fem-threshold", *argv]) == 2
    assert option in capsys.readouterr().err


def test_a_mesh_too_fine_for_the_dense_count_is_refused(monkeypatch):
    """Reference: the library's contract, ValueError naming maxh above MAX_DENSE_DOFS, before any count."""
    monkeypatch.setattr(flat_layer, "MAX_DENSE_DOFS", 100)
    with pytest.raises(ValueError, match="maxh"):
        flat_layer.fem_threshold(2.12, maxh=0.4)


def test_unexplained_counts_flags_a_spurious_count():
    """Reference: at alpha = 7 the formula calls modes 1-3 of X = 1 stable or not by hand."""
    values = flat_layer.alpha_star(flat_layer.mode_wavenumbers(1.0))
    predicted = int(np.sum(values < 7.0))
    assert flat_layer.unexplained_counts(1.0, [(7.0, predicted)]) == []
    assert flat_layer.unexplained_counts(1.0, [(7.0, predicted + 1)]) == [(7.0, predicted + 1, predicted)]
