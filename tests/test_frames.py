"""The frame conventions (turbine/frames.py): a twisted cantilever under a downwind load deflects
toward the leading edge, by the amount an independent computation gives, in both models.

References: the closed form of a uniform twisted section, u_in / F_out = sin b cos b (1/k_f - 1/k_e)
with k = 3 EI / L^3 (tip load) or 8 EI / L^4 (uniform load); tests/beam_fe.py, whose section
tensor is rotated from the geometry of the stated convention, not from the package's formula.
"""
import math

import numpy as np
import pytest

import exudyn as exu

from beam_fe import galerkin_tip_deflection, static_tip_deflection_under_load
from turbine.case import Case
from turbine.devices import make_devices
from turbine.frames import chord_axis, flap_axis, twisted_stiffness


def test_single_section_moves_toward_the_leading_edge_under_a_downwind_load():
    ee, ef, b = 8e9, 2e9, math.radians(13.3)
    ei_in, ei_out, ei_io = twisted_stiffness(ee, ef, b)
    assert ei_io < 0.0
    u = np.linalg.solve([[ei_in, ei_io], [ei_io, ei_out]], [0.0, 1.0])   # curvature per unit moment
    assert u[0] == pytest.approx(math.sin(b) * math.cos(b) * (1 / ef - 1 / ee), rel=1e-12)
    # the chord turns its leading edge upwind (negative out-of-plane) for twist toward feather
    assert chord_axis(b)[1] < 0 and flap_axis(b)[0] > 0


@pytest.mark.parametrize("load, factor", [("tip", 1 / 3), ("uniform", 1 / 8)])
def test_beam_fe_matches_the_closed_form_for_a_uniform_twisted_cantilever(load, factor):
    L, ee, ef, b = 61.5, 1e10, 2e9, math.radians(10.0)
    v, w = static_tip_deflection_under_load(np.array([0.0, L]), np.full(2, ee), np.full(2, ef), np.full(2, b),
                                            load=load, n_el=40)
    scale = factor * L**3 * (L if load == "uniform" else 1.0)
    assert v == pytest.approx(scale * math.sin(b) * math.cos(b) * (1 / ef - 1 / ee), rel=1e-6)
    assert w == pytest.approx(scale * (math.sin(b) ** 2 / ee + math.cos(b) ** 2 / ef), rel=1e-6)
    assert v > 0


def _deck_fe(nrel, load):
    d = nrel.deck.blades[0]
    L = nrel.blade_length_m
    return d.span_fraction * L, d.edge_stiffness, d.flap_stiffness, d.structural_twist_rad


@pytest.mark.parametrize("source", ["paper", "elastodyn"])
@pytest.mark.parametrize("load", ["tip", "uniform"])
def test_reduced_model_twisted_cantilever(nrel, nrel_elastodyn_shapes, source, load):
    """The reduced model's blade, parked, no gravity, under a downwind load: the static in-plane
    tip deflection is toward the leading edge and equals the FE's Ritz solution on the same two
    shapes within 2 %. (Against the full FE the one-shape-per-direction model is stiffer: the
    coupled in-plane deflection is 15-21 % smaller, docs/frames.md.)"""
    from reduced_model.model import parameters_for, static_equilibrium
    tb = nrel if source == "paper" else nrel_elastodyn_shapes
    b = tb.blade
    case = Case(tb, make_devices("none", tb), rpm=0.0, gravity=False)
    p = parameters_for(case)
    F = np.zeros(12)
    x = np.linspace(0.0, tb.blade_length_m, 20001)
    F[8] = 1.0 if load == "tip" else float(np.trapezoid(b.phi_out(x), x))
    active = np.array([0, 2, 4, 6, 8, 9, 10, 11])
    q = static_equilibrium(p, active, 0.0, F, with_forcing=False)
    v_ref, w_ref = galerkin_tip_deflection(*_deck_fe(tb, load), b.phi_in, b.phi_out, load=load)
    assert q[0] > 0.0
    assert q[0] == pytest.approx(v_ref, rel=0.02)
    assert q[8] == pytest.approx(w_ref, rel=0.02)


def test_multibody_twisted_cantilever(nrel):
    """The multibody blade, parked, no gravity, settled under a small downwind load (tip and
    uniform, linear range): in-plane and out-of-plane tip deflections within 2 % of the full FE."""
    from multibody_model.assembly import MultibodyOptions, build_assembly
    from multibody_model.model import simulation_settings
    asm = build_assembly(nrel, make_devices("none", nrel), psi_start=0.0, options=MultibodyOptions(), gravity=False)
    xn = asm.sections.x_nodes_m
    le = np.diff(xn)
    hat = np.zeros(xn.size)
    hat[:-1] += le / 2
    hat[1:] += le / 2
    e_in = np.array([0.0, 1.0, 0.0])      # blade 1 points up at psi = 0
    for load, size in (("tip", 1e3), ("uniform", 20.0)):
        f = np.zeros(asm.n_load)
        if load == "tip":
            f[asm.load_coord[0, -1, 0]] = size
        else:
            f[asm.load_coord[0, :, 0]] = size * hat
        asm.mbs.SetObjectParameter(asm.load_object, "forceVector", f)
        # the pre-roll tip dashpots stay on: a damped settling to the static state
        exu.SolveDynamic(asm.mbs, simulation_settings(0.02, 40.0, 0.8), exu.DynamicSolverType.GeneralizedAlpha)
        q = asm.mbs.systemData.GetODE2Coordinates()
        assert np.max(np.abs(asm.mbs.systemData.GetODE2Coordinates_t())) < 1e-6
        tip = q[asm.blade_coord[0, -1]] - q[asm.hub_coord[:3]]
        v_fe, w_fe = static_tip_deflection_under_load(*_deck_fe(nrel, load), load=load)
        assert tip @ e_in / size > 0.0
        assert tip @ e_in / size == pytest.approx(v_fe, rel=0.02)
        assert tip[0] / size == pytest.approx(w_fe, rel=0.02)
