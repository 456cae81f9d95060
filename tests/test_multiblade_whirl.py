"""The fixed-frame whirl frequencies read off a spectrum of a simulated free response, independently
of the multi-blade (Coleman) transform's shift by +-1P."""
import numpy as np
import pytest

from reduced_model import simulate, system_for
from reduced_model.modal import multiblade_frequencies
from turbine.case import Case
from turbine.devices import make_devices


def _spectral_peak(t, z, f_lo, f_hi):
    """The frequency [Hz] of the largest peak of |FFT(z)| in f_lo..f_hi (Hann window, zero-padded,
    parabolic interpolation of the peak on the log magnitude)."""
    dt = t[1] - t[0]
    n_fft = 1 << 17
    spec = np.abs(np.fft.fft((z - z.mean()) * np.hanning(z.size), n_fft))
    f = np.fft.fftfreq(n_fft, dt)
    band = np.flatnonzero((f >= f_lo) & (f <= f_hi))
    k = band[np.argmax(spec[band])]
    l0, l1, l2 = np.log(spec[k - 1]), np.log(spec[k]), np.log(spec[k + 1])
    return float(f[k] + 0.5 * (l0 - l2) / (l0 - 2 * l1 + l2) / (n_fft * dt))


def test_in_plane_whirls_in_the_fixed_frame_from_a_free_response(nrel):
    """The reduced model at 12.1 rpm (no gravity, no dampers), released from rest with blade 1 bent
    in-plane: seen from the hub the blades' in-plane deflection z = (2/3) sum_i q_i,in exp(i Psi_i),
    Psi_i = Omega t + 2 pi (i - 1) / 3, whirls. Its spectrum has one peak turning with the rotor
    (f > 0, the forward whirl) and one against it (f < 0, the backward whirl); their frequencies are
    the multi-blade analysis' fixed-frame frequencies within 0.002 Hz (1P = 0.2 Hz: a whirl sense
    swapped or a shift of the wrong sign would be 0.4 Hz off)."""
    case = Case(nrel, make_devices("none", nrel), rpm=12.1, duration_s=120.0, dt_s=0.01, gravity=False,
                initial="rest")
    s = system_for(case)
    q0 = np.zeros(len(s.active))
    q0[list(s.dof_names).index("q1_in")] = 0.5
    r = simulate(case, q0=q0)
    assert not r.failed
    omega = 12.1 * np.pi / 30
    psi = omega * r.t[None, :] + case.azimuth0_rad + 2 * np.pi * np.arange(3)[:, None] / 3
    q_in = np.array([r.q[list(r.dof_names).index(f"q{i}_in")] for i in (1, 2, 3)])
    z = (2.0 / 3.0) * np.sum(q_in * np.exp(1j * psi), axis=0)
    forward = _spectral_peak(r.t, z, 0.6, 2.5)
    backward = _spectral_peak(r.t, z, -2.5, -0.6)
    mbc = multiblade_frequencies(s)["in"]
    assert forward == pytest.approx(mbc["forward_whirl"]["fixed_hz"], abs=0.002)
    assert -backward == pytest.approx(mbc["backward_whirl"]["fixed_hz"], abs=0.002)
    assert forward - abs(backward) == pytest.approx(2 * 12.1 / 60, abs=0.02)     # the two whirls about 2P apart
