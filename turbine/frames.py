"""The frames and sign conventions every part of ccatmd follows (drawing: docs/frames.md).

Inertial (docs/model.md §1): X downwind (fore-aft), Y side-to-side, Z up; gravity along -Z.
Blade i at azimuth psi_i (0 = pointing up), rotating unit vectors:
- e_r = (0, sin psi, cos psi): radial, root to tip;
- e_in = (0, cos psi, -sin psi): in-plane, positive in the direction of rotation, i.e. toward
  the leading edge, where the driving tangential aerodynamic load pT points;
- e_out = X: out-of-plane, positive downwind, where the thrust load pN points.
d e_r/dt = Omega e_in: the rotor turns from +Z toward +Y (about -X).

Section angles (structural twist, aerodynamic twist, pitch) are positive toward feather, as the
OpenFAST decks (ElastoDyn StrcTwst, AeroDyn BlTwist, BlPitch): the leading edge turns upwind.
At twist beta, in (in-plane, out-of-plane) components:
- chord (edgewise principal axis, trailing edge to leading edge): ( cos beta, -sin beta);
- flapwise principal axis (normal to the chord, pointing downwind):  ( sin beta,  cos beta).
A section with flapwise stiffness k_f < edgewise k_e therefore moves toward the leading edge
under a downwind load: u_in / F_out = sin beta cos beta (1/k_f - 1/k_e) > 0.

Signed outputs: tip_in_plane_m > 0 toward the leading edge, tip_out_of_plane_m > 0 downwind,
both relative to the hub, in the rotating frame of their blade.
"""
from __future__ import annotations

import numpy as np

__all__ = ["SIGN_CONVENTION", "chord_axis", "flap_axis", "twisted_stiffness"]

SIGN_CONVENTION = {
    "tip_in_plane_m": "in-plane tip displacement relative to the hub, positive in the direction of "
                      "rotation (toward the leading edge)",
    "tip_out_of_plane_m": "out-of-plane tip displacement relative to the hub, positive downwind",
    "twist_and_pitch": "positive toward feather (leading edge upwind), as the OpenFAST decks",
}
"""What the signed response fields mean (simulate --json states it)."""


def chord_axis(twist_rad):
    """(in, out) components of the chord direction toward the leading edge at twist beta."""
    b = np.asarray(twist_rad, dtype=float)
    return np.cos(b), -np.sin(b)


def flap_axis(twist_rad):
    """(in, out) components of the flapwise principal direction (normal to the chord, downwind)."""
    b = np.asarray(twist_rad, dtype=float)
    return np.sin(b), np.cos(b)


def twisted_stiffness(ei_edge, ei_flap, twist_rad):
    """(EI_in, EI_out, EI_inout) [N m^2] of a section with principal stiffnesses EI_edge (about
    the flap axis, bending along the chord) and EI_flap, twisted by beta toward feather.

    The bending energy per length is 1/2 (EI_in u_in''^2 + 2 EI_inout u_in'' u_out''
    + EI_out u_out''^2), the principal one 1/2 (EI_edge v_c''^2 + EI_flap v_f''^2) with v_c, v_f
    the displacements along the chord and flap axes. This is the paper's Eq. 8 with
    EI_inout = -(EI_edge - EI_flap)/2 sin 2 beta: the paper prints +, which with the decks' beta
    (toward feather) and in-plane toward the leading edge would pull the tip toward the trailing
    edge under thrust (docs/derivation.md).
    """
    ci, co = chord_axis(twist_rad)
    fi, fo = flap_axis(twist_rad)
    ei_edge = np.asarray(ei_edge, dtype=float)
    ei_flap = np.asarray(ei_flap, dtype=float)
    return (ei_edge * ci * ci + ei_flap * fi * fi,
            ei_edge * co * co + ei_flap * fo * fo,
            ei_edge * ci * co + ei_flap * fi * fo)
