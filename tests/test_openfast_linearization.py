"""OpenFAST's linearization in multi-blade coordinates (openfast_model/linearization.py): the
transform against a closed form, and the shipped linearizations (OpenFAST v5.0.0, NREL 5 MW,
12 m/s, pitch 0, 12.1 rpm) against what ElastoDyn's inputs fix."""
import math

import numpy as np
import pytest

from openfast_model.linearization import mbc_state_matrix, named_modes, rotor_modes
from openfast_model.reference import LINEARIZATION_AERO, load_linearization
from turbine.constants import PAPER_ROTOR_SPEED_RPM, RPM_TO_RAD_S


def _ed_descriptions():
    """State descriptions and rotating flags as ElastoDyn writes them (tower, then blade edge)."""
    d = ["ED 1st tower side-to-side bending mode DOF (internal DOF index = DOF_TSS1), m"]
    d += [f"ED 1st edgewise bending-mode DOF of blade {i} (internal DOF index = DOF_BE({i},1)), m" for i in (1, 2, 3)]
    d += ["ED First time derivative of 1st tower side-to-side bending mode DOF (internal DOF index = DOF_TSS1), m/s"]
    d += [f"ED First time derivative of 1st edgewise bending-mode DOF of blade {i} (internal DOF index = DOF_BE({i},1)"
          for i in (1, 2, 3)]
    return d, [False, True, True, True] * 2


def test_three_identical_blades_split_into_collective_and_two_whirls_omega_apart():
    """Uncoupled identical blades (rotating frame) q'' + 2 zeta w q' + w^2 q = 0 and a tower: in
    multi-blade coordinates the system is time invariant; its eigenvalues are the blade's
    lambda (collective) and lambda -/+ i Omega (backward and forward whirl), the tower's own."""
    w, zeta, Om = 2 * math.pi * 1.1, 0.02, PAPER_ROTOR_SPEED_RPM * RPM_TO_RAD_S
    wt, zt = 2 * math.pi * 0.31, 0.01
    k = np.diag([wt**2, w**2, w**2, w**2])
    c = np.diag([2 * zt * wt, 2 * zeta * w, 2 * zeta * w, 2 * zeta * w])
    A = np.block([[np.zeros((4, 4)), np.eye(4)], [-k, -c]])
    d, rot = _ed_descriptions()
    mats = [mbc_state_matrix(A, psi, Om, d, rot) for psi in (0.0, 0.7, 2.9)]
    for m in mats[1:]:
        np.testing.assert_allclose(m, mats[0], atol=1e-12)
    lam_b = complex(-zeta * w, w * math.sqrt(1 - zeta**2))
    got = sorted((x for x in np.linalg.eigvals(mats[0]) if x.imag > 0), key=lambda x: x.imag)
    want = sorted([complex(-zt * wt, wt * math.sqrt(1 - zt**2)), lam_b - 1j * Om, lam_b, lam_b + 1j * Om],
                  key=lambda x: x.imag)
    np.testing.assert_allclose(got, want, atol=1e-10)
    named = named_modes(rotor_modes(mats[0], d, rot))
    assert named["edge"]["damped_frequency_hz"] == pytest.approx(lam_b.imag / (2 * math.pi), rel=1e-10)
    assert named["edge_backward"]["damped_frequency_hz"] == pytest.approx((lam_b.imag - Om) / (2 * math.pi), rel=1e-10)
    assert named["edge_forward"]["damped_frequency_hz"] == pytest.approx((lam_b.imag + Om) / (2 * math.pi), rel=1e-10)


@pytest.mark.parametrize("aero", LINEARIZATION_AERO)
def test_the_shipped_linearizations_cover_a_revolution_at_the_case_speed(aero):
    lin = load_linearization(aero)
    assert lin["rotor_speed_rpm"] == pytest.approx(12.1, rel=1e-4)
    steps = np.diff(np.unwrap(np.radians(lin["azimuths_deg"])))
    assert len(lin["azimuths_deg"]) == 36
    # OpenFAST linearizes at the step nearest each time: 10 deg apart to within 0.005 s of rotation
    np.testing.assert_allclose(np.degrees(steps), 10.0, atol=0.005 * 72.6 + 1e-6)
    assert lin["spread"] < 0.05          # gravity and shear leave A_mbc nearly constant over the turn
    n = lin["named"]
    assert n["edge_forward"]["damped_frequency_hz"] - n["edge_backward"]["damped_frequency_hz"] == pytest.approx(
        2 * PAPER_ROTOR_SPEED_RPM / 60.0, rel=0.05)         # the whirls lie 2 Omega apart in the fixed frame


def test_without_aerodynamics_the_edge_mode_keeps_elastodyns_structural_damping():
    """ElastoDyn's blade file gives the edge mode 0.477465 % of critical damping; turning without
    aerodynamics the linearized edge mode keeps it within 5 % (the rotation changes the mode's
    frequency by about 1 %, so the ratio moves by about as much)."""
    from turbine import load_turbine
    lin = load_linearization("none")
    tb = load_turbine()
    zeta0 = tb.blade.damping_ratio_in
    assert zeta0 == pytest.approx(0.00477465, rel=1e-6)
    edge = lin["named"]["edge"]
    assert edge["damping_ratio"] == pytest.approx(zeta0, rel=0.05)


def test_frequencies_puts_openfasts_linearization_beside_ours(capsys):
    """`ccatmd frequencies --wind 12 --pitch 0 --aero two-way`: OpenFAST's modes beside the
    reduced model's. The collective edge mode's frequency is a modal property both codes get
    from one shape per direction: within 1 % (the damping they part on is in docs/openfast.md)."""
    import json

    from validation.cli import main
    code = main(["frequencies", "--wind", "12", "--pitch", "0", "--aero", "two-way", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0
    of = out["openfast_linearization"]
    assert set(LINEARIZATION_AERO) <= set(of)
    ours = out["models"]["reduced"]["damping"]["rotating"]["edge"]["frequency_hz"]
    assert ours == pytest.approx(of["frozen"]["edge"]["frequency_hz"], rel=0.01)
    # elsewhere (another wind) nothing is put beside
    main(["frequencies", "--wind", "14", "--pitch", "0", "--aero", "two-way", "--json"])
    assert "openfast_linearization" not in json.loads(capsys.readouterr().out)
