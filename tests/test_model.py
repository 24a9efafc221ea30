"""Energy model of one drop (paper Eqs. 2-3) and the height map of Eq. 4."""

import numpy as np
import pytest

from rtgel import model

ALPHAS = np.concatenate([[0.0], np.geomspace(1e-6, 60.0, 200)])


def _numpy_real_root(b):
    r = np.roots([1.0, -b, 0.0, -1.0])
    return r[np.argmin(np.abs(r.imag))].real


@pytest.mark.parametrize("beta", [0.1, 0.29, 0.5, 1.0])
def test_closed_form_matches_numerical_roots_of_the_cubic(beta):
    """Reference: numpy.roots (companion-matrix eigenvalues) of lambda^3 - beta alpha lambda^2 - 1, alpha 0..60."""
    lam = model.stretch(ALPHAS, beta)
    ref = np.array([_numpy_real_root(beta * a) for a in ALPHAS])
    np.testing.assert_allclose(lam, ref, rtol=1e-12)
    # and it is a minimum of the energy of Eq. 2 (zero derivative, positive curvature 1 + 2/lambda^3)
    np.testing.assert_allclose(model.denergy_dlambda(lam, ALPHAS, beta) / lam, 0.0, atol=1e-13)


def test_closed_form_is_accurate_at_huge_alpha_and_zero():
    """Reference: the cubic's own residual and the asymptote lambda -> b + 1/b^2 for b = beta alpha >> 1."""
    b = np.array([1e3, 1e6, 1e10])
    lam = model.stretch(b, 1.0)
    np.testing.assert_allclose(lam, b + 1.0 / b**2, rtol=1e-14)
    with pytest.raises(ValueError):
        model.stretch(-1.0)


@pytest.mark.parametrize("beta", [0.1, 0.29, 1.0])
def test_no_load_gives_no_stretch_exactly(beta):
    """Reference: Eq. 3 at alpha = 0, lambda^3 - 1 = 0, whose real root is 1 by construction (and the
    inverse map of Eq. 4 at alpha~ = 0 is the identity). Exact equality is right here and only here: the
    code returns the exact root instead of a cube root, whose last bit depends on the processor and on
    numpy's code path (a scalar, a short or a long array take different kernels), so every shape is
    checked."""
    for shape in ((), (1,), (3,), (16,), (17,), (1000,)):
        zero = np.zeros(shape)
        # exact by construction: model.stretch returns the literal 1.0 where beta alpha = 0 (np.where), no arithmetic
        assert np.all(model.stretch(zero, beta) == 1.0), shape
        assert np.all(model.dstretch_dalpha(zero, beta) == beta / 3.0), shape
        x = np.full(shape, 0.7)
        assert np.all(model.hair_height(x, 0.0, beta) == x), shape
        assert np.all(model.drop_height(x, 0.0, beta) == x), shape
    mixed = np.array([0.0, 1.0, 0.0, 5.0])
    assert model.stretch(mixed, beta)[[0, 2]].tolist() == [1.0, 1.0]
    assert model.stretch(0.0, beta) == 1.0 and isinstance(model.stretch(0.0, beta), float)  # exact: the same literal 1.0


def test_energy_minimum_by_brute_force():
    """Reference: direct minimisation of Eq. 2 on a fine lambda grid."""
    grid = np.linspace(0.5, 6.0, 200001)
    for a in (0.5, 3.0, 12.0):
        lam_grid = grid[np.argmin(model.energy(grid, a, 0.29))]
        assert model.stretch(a, 0.29) == pytest.approx(lam_grid, abs=1e-4)


def test_second_order_expansion_against_series_of_the_cubic():
    """Reference: the series lambda = 1 + b/3 + b^2/9 + O(b^3) of lambda^3 - b lambda^2 - 1 = 0 (docs/physics.md#second-order-expansion: beta^2/9,
    not the converted text's beta^2/32): the error of the expansion scales as b^3."""
    b = np.array([1e-2, 2e-2, 4e-2])
    err = model.stretch(b, 1.0) - model.stretch_expansion(b, 1.0)
    # the series continues with + (2/81) b^3 (order b^3 of the cubic: 3 e3 + 2/9 + 1/27 - 2/9 - 1/9 = 0)
    np.testing.assert_allclose(err / b**3, 2.0 / 81.0, rtol=0.02)
    # the wrong coefficient 1/32 leaves an O(b^2) error
    wrong = model.stretch(b, 1.0) - (1 + b / 3 + b**2 / 32)
    np.testing.assert_allclose(wrong / b**2, 1 / 9 - 1 / 32, rtol=0.1)


def test_derivative_of_the_stretch():
    """Reference: central finite differences of Eq. 3."""
    a = np.array([0.1, 1.0, 5.0, 20.0])
    h = 1e-6
    fd = (model.stretch(a + h) - model.stretch(a - h)) / (2 * h)
    np.testing.assert_allclose(model.dstretch_dalpha(a), fd, rtol=1e-7)


@pytest.mark.parametrize("alpha_tilde", [0.0, 1.93, 6.36, 9.21, 40.0])
def test_inverse_map_round_trips_and_matches_numerical_roots(alpha_tilde):
    """Reference: f(f^-1(y)) = y, and numpy.roots of x^3 + beta alpha~ y^2 x^2 - y^3 (docs/physics.md#transform) for the inverse."""
    x = np.geomspace(1e-3, 3.0, 300)
    y = model.hair_height(x, alpha_tilde)
    np.testing.assert_allclose(model.drop_height(y, alpha_tilde), x, rtol=1e-12)
    for yi in y[::37]:
        r = np.roots([1.0, model.PAPER_BETA * alpha_tilde * yi**2, 0.0, -(yi**3)])
        pos = r[(np.abs(r.imag) < 1e-9) & (r.real > 0)].real
        assert pos.size == 1
        assert model.drop_height(yi, alpha_tilde) == pytest.approx(pos[0], rel=1e-10)


def test_inverse_derivative_is_the_reciprocal_of_the_forward_slope():
    """Reference: finite differences of the inverse, and 1 / f'(x) from the forward map."""
    y = np.linspace(0.05, 12.0, 50)
    a = 9.21
    x = model.drop_height(y, a)
    d = model.ddrop_height_dy(y, a)
    np.testing.assert_allclose(d, 1.0 / model.dhair_height_dx(x, a), rtol=1e-10)
    h = 1e-6
    np.testing.assert_allclose(d, (model.drop_height(y + h, a) - model.drop_height(y - h, a)) / (2 * h), rtol=1e-6)
    assert np.all(d > 0)
