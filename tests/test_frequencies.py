"""Frequencies of the reduced model against the paper and the NREL report, and analytic cases."""
import json
import math

import numpy as np
import pytest

from reduced_model import matrices as mx
from reduced_model.modal import floquet_multipliers, frozen_modes
from reduced_model.parameters import build_parameters
from reduced_model.statespace import ReducedSystem
from turbine.constants import RPM_TO_RAD_S
from turbine.case import Case
from turbine.devices import make_devices
from validation.cli import main


@pytest.fixture(scope="module")
def freq_json(capsys_module=None):
    import io
    import contextlib
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(["frequencies", "--model", "reduced", "--json"])
    assert code == 0
    return json.loads(buf.getvalue())


def test_cli_frequencies_against_paper_and_nrel(freq_json):
    r = freq_json["models"]["reduced"]
    parked, rot = r["parked"], r["rotating"]
    assert freq_json["rpm"] == 12.1 and rot["rpm"] == 12.1 and parked["rpm"] == 0.0
    # paper Table 1 (1.0606 / 0.6767 Hz) within 5 %, NREL Table 9-1 tower within 3 %
    assert parked["blade_in_plane_hz"] == pytest.approx(1.0606, rel=0.05)
    assert rot["blade_in_plane_hz"] == pytest.approx(1.0606, rel=0.05)
    assert parked["blade_out_of_plane_hz"] == pytest.approx(0.6767, rel=0.05)
    for d in (parked, rot):
        assert d["tower_side_side_hz"] == pytest.approx(0.312, rel=0.03)
        assert d["tower_fore_aft_hz"] == pytest.approx(0.324, rel=0.03)
    for k in ("blade_in_plane_hz", "blade_out_of_plane_hz", "tower_side_side_hz", "tower_fore_aft_hz", "rpm"):
        assert k in r
    ch = r["change_with_speed_percent"]
    # flap stiffens strongly (centrifugal only); in-plane much less, since rotation softens it
    assert ch["blade_out_of_plane_hz"] > 4.0
    assert 0.0 < ch["blade_in_plane_hz"] < 0.3 * ch["blade_out_of_plane_hz"]


def _lone_blade(nrel, rpm):
    """A blade alone: nacelle held, no gravity, no flap-edge coupling."""
    p = build_parameters(nrel, make_devices("none", nrel), rpm)
    p[mx.P_G] = 0.0
    p[mx.P_KC] = 0.0
    return ReducedSystem(p, False, hold=("qn_in", "qn_out"))


@pytest.mark.parametrize("rpm", [0.0, 12.1, 20.0])
def test_lone_blade_frequencies_are_the_analytic_rayleigh_values(nrel, rpm):
    # Southwell form: w_in^2 = (ke_in + W^2 (kg_in - m2_in)) / m2_in, w_out^2 = (ke_out + W^2 kg_out) / m2_out
    b = nrel.blade
    W = rpm * RPM_TO_RAD_S
    f_in = math.sqrt((b.ke_in + W**2 * (b.kg_per_omega2_in - b.m2_in)) / b.m2_in) / (2 * math.pi)
    f_out = math.sqrt((b.ke_out + W**2 * b.kg_per_omega2_out) / b.m2_out) / (2 * math.pi)
    modes = frozen_modes(_lone_blade(nrel, rpm), 0.0)
    fin = sorted(m.frequency_hz for m in modes if m.group == "blade_in_plane")
    fout = sorted(m.frequency_hz for m in modes if m.group == "blade_out_of_plane")
    np.testing.assert_allclose(fin, f_in, rtol=1e-9)
    np.testing.assert_allclose(fout, f_out, rtol=1e-9)


def test_floquet_of_a_time_invariant_rotor_equals_its_eigenvalues(nrel):
    # nacelle held and no gravity: the rotating-frame system is time invariant, so the
    # Floquet multipliers must be exp(lambda T) of its eigenvalues
    s = _lone_blade(nrel, 12.1)
    mu = floquet_multipliers(s, damped=True, steps=50)
    lam = np.linalg.eigvals(s.state_matrix(0.0))
    expected = np.exp(lam * s.period_s)
    for m in mu:
        assert np.min(np.abs(expected - m)) < 1e-10


def test_matrices_cli(capsys):
    assert main(["matrices", "--device", "ccatmd", "--time", "1.5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["dofs"][:2] == ["q1_in", "d1"] and len(out["dofs"]) == 12
    M = np.array(out["M"])
    assert M.shape == (12, 12) and np.allclose(M, M.T)
    assert main(["matrices", "--device", "none", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["dofs"]) == 8 and np.array(out["K"]).shape == (8, 8)


def test_floquet_multipliers_converge_under_step_refinement(nrel):
    from reduced_model.model import system_for
    from turbine.case import Case
    s = system_for(Case(nrel, make_devices("tmd", nrel), rpm=12.1))
    a = np.sort_complex(floquet_multipliers(s, steps=100))
    b = np.sort_complex(floquet_multipliers(s, steps=200))
    c = np.sort_complex(floquet_multipliers(s, steps=400))
    e1, e2 = np.max(np.abs(a - c)), np.max(np.abs(b - c))
    assert e2 < 1e-8
    assert e1 / e2 > 10   # fourth order: about 16 with each halving


def test_multiblade_modes_agree_with_the_floquet_frequencies(nrel):
    # two methods on the same periodic system: the azimuth-averaged Coleman (MBC) eigenvalues and the
    # Floquet exponents (monodromy); rotating-frame equivalents of collective / backward / forward whirl
    from reduced_model import natural_frequencies, system_for
    from reduced_model.modal import multiblade_frequencies
    from turbine.devices import make_devices
    sys_ = system_for(Case(nrel, make_devices("none", nrel), rpm=12.1, gravity=False))
    mbc = multiblade_frequencies(sys_)
    fl = natural_frequencies(sys_)
    for d, key in (("in", "blade_in_plane_all_hz"), ("out", "blade_out_of_plane_all_hz")):
        modes = ("collective", "backward_whirl", "forward_whirl")
        # each MBC eigenvalue is a Floquet exponent of the periodic system (mod 1P) to round-off
        for m in modes:
            assert abs(mbc[d][m]["rotating_hz"] - mbc[d][m]["mbc_average_rotating_hz"]) < 1e-7
        exact = [mbc[d][m]["rotating_hz"] for m in modes]
        assert len({round(x, 9) for x in exact}) == 3
        # and their mean is the blade frequency natural_frequencies reports (frozen-time branches)
        assert np.mean(exact) == pytest.approx(np.mean(fl[key]), rel=1e-3)
    # the fixed-frame whirls are checked against a simulated response's spectrum in
    # tests/test_multiblade_whirl.py, not against the shift that defines them


def test_whirl_fit_recovers_known_whirls():
    # a synthetic decaying forward whirl at +1.30 Hz and backward at -0.90 Hz in z = zc + i zs
    from multibody_model.frequencies import whirl_frequency
    dt = 0.01
    t = np.arange(0, 40, dt)
    z = np.exp((2j * np.pi * 1.30 - 0.03) * t) + 0.6 * np.exp((-2j * np.pi * 0.90 - 0.03) * t)
    assert whirl_frequency(z, dt, 1.1, 1.5) == pytest.approx(1.30, abs=1e-3)
    assert whirl_frequency(z, dt, -1.1, -0.7) == pytest.approx(-0.90, abs=1e-3)


def test_multiblade_labels_collapse_on_a_rigid_hub(nrel):
    # an isotropic rotor on a rigid hub, no gravity: collective, backward and forward whirl are the
    # same blade mode in the rotating frame (their rotating-frame equivalents coincide), and in
    # the fixed frame the whirls sit at -1P and +1P from it: a swapped whirl sense would put a
    # label 2P away
    from reduced_model import matrices as mx
    from reduced_model.modal import multiblade_frequencies
    from reduced_model.parameters import build_parameters
    from reduced_model.statespace import ReducedSystem
    p = build_parameters(nrel, make_devices("none", nrel), 12.1)
    p[mx.P_G] = 0.0
    p[mx.P_KNS] *= 1e8
    p[mx.P_KNF] *= 1e8
    mbc = multiblade_frequencies(ReducedSystem(p, False))
    f1p = 12.1 / 60
    for d in ("in", "out"):
        f = {m: mbc[d][m]["rotating_hz"] for m in ("collective", "backward_whirl", "forward_whirl")}
        assert max(f.values()) - min(f.values()) < 1e-6 * f["collective"], f
        assert mbc[d]["forward_whirl"]["fixed_hz"] == pytest.approx(f["collective"] + f1p, rel=1e-6)
        assert mbc[d]["backward_whirl"]["fixed_hz"] == pytest.approx(f["collective"] - f1p, rel=1e-6)
