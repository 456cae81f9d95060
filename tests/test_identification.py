"""The matrix pencil (validation/identification.py) on signals whose poles are known exactly."""
import numpy as np
import pytest

from validation.identification import Pole, damped_mode_near, matrix_pencil, modal_amplitudes


def _decay(t, f_n, zeta, a, phase=0.0):
    wn = 2 * np.pi * f_n
    return a * np.exp(-zeta * wn * t) * np.cos(wn * np.sqrt(1 - zeta**2) * t + phase)


def test_lightly_and_heavily_damped_modes_together():
    t = np.arange(0, 12, 0.01)
    x = _decay(t, 1.1, 0.02, 0.3, 0.3) + _decay(t, 0.62, 0.5, 0.1)
    edge = damped_mode_near(x, 0.01, 1.1)
    flap = damped_mode_near(x, 0.01, 0.62)
    assert edge.natural_hz == pytest.approx(1.1, rel=1e-6) and edge.damping_ratio == pytest.approx(0.02, rel=1e-6)
    assert flap.natural_hz == pytest.approx(0.62, rel=1e-6) and flap.damping_ratio == pytest.approx(0.5, rel=1e-6)
    assert matrix_pencil(x, 0.01)[0].natural_hz == pytest.approx(1.1, rel=1e-6)     # largest first


def test_modal_amplitudes_recover_a_mode_shape():
    t = np.arange(0, 10, 0.01)
    p1, p2 = Pole(1.1 * np.sqrt(1 - 0.01**2), 0.01, 1.0), Pole(0.7 * np.sqrt(1 - 0.3**2), 0.3, 1.0)
    shape1, shape2 = np.array([1.0, -0.2, 0.5]), np.array([0.1, 1.0, 0.3])
    sig = np.array([2 * np.real(a * np.exp(p1.s * t)) + 2 * np.real(b * np.exp(p2.s * t))
                    for a, b in zip(shape1 * (0.5 + 0.2j), shape2 * 0.3)])
    A = modal_amplitudes(sig, 0.01, [p1, p2])
    assert np.allclose(A[:, 0] / A[0, 0], shape1 / shape1[0], atol=1e-9)
    assert np.allclose(A[:, 1] / A[1, 1], shape2 / shape2[1], atol=1e-9)


def test_no_mode_in_the_band_is_an_error():
    t = np.arange(0, 10, 0.01)
    with pytest.raises(ValueError, match="no damped mode"):
        damped_mode_near(_decay(t, 1.1, 0.02, 1.0), 0.01, 3.0)
