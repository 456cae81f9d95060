"""Beam section data for the Exudyn blades, from one of three sources, in this order:

1. ``beamdyn``: the turbine's BeamDyn blade (turbine/beamdyn.py): the 6 x 6 stiffness, mass,
   inertias, twist and the stiffness-proportional damping mu of the deck; Exudyn's beam takes a
   diagonal section only, so couplings are condensed, turned into the twist or dropped, and the
   mass-centre offsets dropped, each with its largest size stated (turbine/beamdyn.py
   diagonal_section, which the reduced model's sections share);
2. ``report``: the ElastoDyn blade plus the NREL report's Table 2-1 (EA, GJ, rotary inertias),
   when the deck's stations are that table's (the NREL 5 MW);
3. ``elastodyn``: the ElastoDyn blade plus the stated defaults of ELASTODYN_DEFAULTS for what it
   lacks, with a one-line warning.

Per element (means over the element of the stations' piecewise-linear distributions): bending,
mass, inertias and couplings arithmetic; EA, the shear stiffnesses and GJ harmonic (exact for a
constant-strain element in series; the arithmetic mean made the outer NREL blade 1.9x too stiff
axially, found by the cable-preload test against int dx / EA).

Frames: the Exudyn node's local x is radial, y along the chord toward the leading edge, z = x
cross y (turbine/frames.py); bending about y is flapwise, about z edgewise; stiffness order
[EA, GAy, GAz, GJ, EIy, EIz]. This rotor turns the other way from OpenFAST's (about -X, seen
from upwind: counter-clockwise), so a blade in it is the mirror image of the deck's, and the
deck's section frame (x_l suction side, y_l trailing edge, z_l span, right-handed) maps onto
ours by the reflection x = z_l, y = -y_l, z = -x_l: strains transform with R, curvatures
(pseudovectors) with det(R) R = -R. For uncoupled sections this is a permutation.

Damping: stiffness proportional, per direction, applied as element dashpots (assembly.py; the
Exudyn beam ignores its damping matrix): from the deck's mu (BeamDyn), or 2 zeta / omega with
omega the lone blade's first flap / edge frequency and zeta from ElastoDyn (BldFlDmp/BldEdDmp).
"""
from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

from turbine.beamdyn import BEAMDYN_TO_SECTION_FRAME, principal_sections
from turbine.errors import ModelInputError
from turbine.frames import chord_axis
from turbine.report_table import read_report_blade_table

__all__ = ["BladeBeamSections", "blade_beam_sections", "section_frame", "SHEAR_FACTOR", "ELASTODYN_DEFAULTS",
           "SECTION_SOURCES"]


def section_frame(e_r: np.ndarray, e_in: np.ndarray, twist_rad: float) -> np.ndarray:
    """Rotation matrix (columns: local x, y, z in X, Y, Z) of a blade node: x radial, y along
    the chord toward the leading edge, z = x cross y, the twist toward feather of turbine/frames.py.
    The section's bending stiffness about y is the flapwise one, about z the edgewise one."""
    ci, co = chord_axis(twist_rad)
    chord = ci * e_in + co * np.array([1.0, 0.0, 0.0])
    return np.column_stack([e_r, chord, np.cross(e_r, chord)])


SHEAR_FACTOR = 10.0
"""GA = 10 EA where no deck gives the shear stiffness: shear negligible (the reduced model is
Euler-Bernoulli)."""

ELASTODYN_DEFAULTS = {
    "ea_over_ei_flap_per_m2": 1.72,
    "gj_over_ei_flap": 0.18,
    "ga_over_ea": SHEAR_FACTOR,
}
"""What an ElastoDyn blade file lacks, when no BeamDyn deck or report table gives it: EA and GJ
in proportion to the flapwise stiffness, at the median ratios of the NREL 5 MW (report Table
2-1 over the ElastoDyn FlpStff: EA/EI_flap 0.54-20.8, median 1.72 m^-2; GJ/EI_flap 0.12-1.12,
median 0.18); GA = 10 EA (shear rigid); rotary inertia per length as of a homogeneous section,
m EI / EA about each bending axis (negligible for the first modes: Euler-Bernoulli, like the
reduced model). A blade of other proportions should bring a BeamDyn deck."""

SECTION_SOURCES = ("auto", "beamdyn", "report", "elastodyn")
_WARNED: set = set()


@dataclass(frozen=True)
class BladeBeamSections:
    x_nodes_m: np.ndarray       # (n+1,) node positions from the root
    twist_nodes_rad: np.ndarray
    mass: np.ndarray            # (n,) per element [kg/m]
    stiffness: np.ndarray       # (n, 6, 6) Exudyn order [EA, GAy, GAz, GJ, EIy (flap), EIz (edge)]
    inertia: np.ndarray         # (n, 3, 3) [kg m] about local x (polar), y (flap rotation), z (edge)
    damping_flap_s: float       # stiffness-proportional coefficients [s]: flap bending
    damping_edge_s: float       # edge bending
    damping_torsion_s: float
    source: str = "report"
    notes: tuple = ()

    @property
    def n_elements(self) -> int:
        return self.mass.size

    @property
    def ea(self) -> np.ndarray:
        return self.stiffness[:, 0, 0]

    @property
    def gj(self) -> np.ndarray:
        return self.stiffness[:, 3, 3]

    @property
    def ei_flap(self) -> np.ndarray:
        return self.stiffness[:, 4, 4]

    @property
    def ei_edge(self) -> np.ndarray:
        return self.stiffness[:, 5, 5]


def _grid(L: float, n_elements: int, extra_nodes_m) -> np.ndarray:
    if n_elements < 2:
        raise ModelInputError(f"blade elements = {n_elements} must be >= 2")
    x = np.linspace(0.0, L, n_elements + 1)
    for xe in extra_nodes_m:
        if np.min(np.abs(x - xe)) > 1e-9 * L:
            x = np.sort(np.append(x, xe))
    return x


class _Means:
    """Element means of distributions given at stations xs (piecewise linear between them)."""

    def __init__(self, x: np.ndarray, xs: np.ndarray):
        L = x[-1]
        n = x.size - 1
        self.x, self.xs = x, xs
        self.fine = np.union1d(np.linspace(0.0, L, 40 * n + 1), np.union1d(xs, x))
        self.fine_h = np.union1d(np.linspace(0.0, L, 400 * n + 1), np.union1d(xs, x))

    def _mean(self, values, grid):
        c = np.concatenate(([0.0], np.cumsum(0.5 * (values[1:] + values[:-1]) * np.diff(grid))))
        return np.diff(np.interp(self.x, grid, c)) / np.diff(self.x)

    def arithmetic(self, v):
        return self._mean(np.interp(self.fine, self.xs, np.asarray(v, dtype=float)), self.fine)

    def harmonic(self, v):
        """le / int dx / v(x): a constant-strain element in series."""
        return 1.0 / self._mean(1.0 / np.interp(self.fine_h, self.xs, np.asarray(v, dtype=float)), self.fine_h)


def _diag_stiffness(ea, ga, gj, ei_flap, ei_edge):
    K = np.zeros((ea.size, 6, 6))
    for i, v in enumerate((ea, ga, ga, gj, ei_flap, ei_edge)):
        K[:, i, i] = v
    return K


def _diag_inertia(i_flap, i_edge):
    J = np.zeros((i_flap.size, 3, 3))
    J[:, 0, 0], J[:, 1, 1], J[:, 2, 2] = i_flap + i_edge, i_flap, i_edge
    return J


def _modal_damping(deck, flap_hz, edge_hz):
    zf, ze = deck.flap_damping_ratio, deck.edge_damping_ratio
    df, de = 2 * zf / (2 * np.pi * flap_hz), 2 * ze / (2 * np.pi * edge_hz)
    return df, de, df


def _report_matches(deck) -> bool:
    rep = read_report_blade_table()
    return rep.span_fraction.size == deck.span_fraction.size and \
        float(np.max(np.abs(rep.span_fraction - deck.span_fraction))) <= 1e-4


def _from_report(turbine, x, flap_hz, edge_hz) -> BladeBeamSections:
    deck = turbine.deck.blades[0]
    rep = read_report_blade_table()
    xs = deck.span_fraction * turbine.blade_length_m
    m = _Means(x, xs)
    adj = deck.adj_mass
    ea = m.harmonic(rep.ea)
    K = _diag_stiffness(ea, SHEAR_FACTOR * ea, m.harmonic(rep.gj), m.arithmetic(deck.flap_stiffness),
                        m.arithmetic(deck.edge_stiffness))
    df, de, dt = _modal_damping(deck, flap_hz, edge_hz)
    return BladeBeamSections(x, np.interp(x, xs, deck.structural_twist_rad), m.arithmetic(deck.mass_per_length), K,
                             _diag_inertia(adj * m.arithmetic(rep.flap_inertia), adj * m.arithmetic(rep.edge_inertia)),
                             df, de, dt, "report", ("EA, GJ and the rotary inertias from the NREL report's Table 2-1; "
                                                    f"GA = {SHEAR_FACTOR:g} EA",))


def _from_elastodyn(turbine, x, flap_hz, edge_hz) -> BladeBeamSections:
    deck = turbine.deck.blades[0]
    xs = deck.span_fraction * turbine.blade_length_m
    m = _Means(x, xs)
    d = ELASTODYN_DEFAULTS
    ei_f = m.arithmetic(deck.flap_stiffness)
    ea = m.harmonic(d["ea_over_ei_flap_per_m2"] * deck.flap_stiffness)
    K = _diag_stiffness(ea, d["ga_over_ea"] * ea, m.harmonic(d["gj_over_ei_flap"] * deck.flap_stiffness), ei_f,
                        m.arithmetic(deck.edge_stiffness))
    mass = m.arithmetic(deck.mass_per_length)
    df, de, dt = _modal_damping(deck, flap_hz, edge_hz)
    note = (f"sections from the ElastoDyn blade alone; defaults for what it lacks (multibody_model/sections.py "
            f"ELASTODYN_DEFAULTS): EA = {d['ea_over_ei_flap_per_m2']:g}/m^2 x EI_flap, GJ = {d['gj_over_ei_flap']:g} "
            f"EI_flap (the NREL 5 MW's median ratios), GA = {d['ga_over_ea']:g} EA, rotary inertia m EI/EA")
    if str(deck.path) not in _WARNED:          # once per blade deck and process
        _WARNED.add(str(deck.path))
        print(f"ccatmd: warning: {note}", file=sys.stderr)
    return BladeBeamSections(x, np.interp(x, xs, deck.structural_twist_rad), mass, K,
                             _diag_inertia(mass * K[:, 4, 4] / ea, mass * K[:, 5, 5] / ea), df, de, dt, "elastodyn",
                             (note,))


def _from_beamdyn(turbine, x, bd) -> BladeBeamSections:
    L = turbine.blade_length_m
    xs = bd.eta * L
    m = _Means(x, xs)
    diag, theta, worst = principal_sections(bd)
    n = x.size - 1
    K = np.zeros((n, 6, 6))
    for i in range(6):                                          # EA, GA, GJ in series: harmonic
        K[:, i, i] = m.harmonic(diag[:, i]) if i < 4 else m.arithmetic(diag[:, i])
    M = bd.mass
    mass = M[:, 0, 0]
    J_l = M[:, 3:, 3:]                                          # about x_l, y_l, z_l
    R = BEAMDYN_TO_SECTION_FRAME
    J_e = np.einsum("ij,njk,lk->nil", R, J_l, R)                # a tensor: R J R^T
    # in the node frame, which is turned by theta about x (the principal axes of bending)
    c, s_ = np.cos(theta), np.sin(theta)
    Rx = np.zeros((xs.size, 3, 3))
    Rx[:, 0, 0], Rx[:, 1, 1], Rx[:, 1, 2], Rx[:, 2, 1], Rx[:, 2, 2] = 1.0, c, s_, -s_, c
    J_e = np.einsum("nij,njk,nlk->nil", Rx, J_e, Rx)
    J = np.stack([np.stack([m.arithmetic(J_e[:, i, j]) for j in range(3)], axis=1) for i in range(3)], axis=1)
    x_cm, y_cm = M[:, 1, 5] / mass, -M[:, 0, 5] / mass
    notes = [f"sections from the BeamDyn deck {bd.path.name}"]
    if max(worst.values()) > 0:
        notes.append("couplings (largest |K_ij| / sqrt(K_ii K_jj)): axial with bending/torsion "
                     f"{worst['axial-bending/torsion']:.3f} condensed (stiffness about the tension centre), "
                     f"bending-bending {worst['bending-bending']:.3f} by turning to the principal axes (up to "
                     f"{np.degrees(np.max(np.abs(theta))):.1f} deg added to the twist), shear with the rest "
                     f"{worst['shear couplings']:.3f} dropped: Exudyn 1.13's beam takes a diagonal section only")
    else:
        notes.append("it has no couplings")
    off = float(np.max(np.hypot(x_cm, y_cm)))
    if off > 0:
        notes.append(f"mass-centre offsets dropped (Exudyn's beam section has none): up to {off:.3f} m")
    if not bd.straight:
        notes.append(f"the reference axis' pre-bend / sweep (up to {np.max(np.abs(bd.key_points[:, :2])):.2f} m) "
                     f"is not modelled: the beam is straight along the pitch axis")
    if abs(bd.length_m - L) > 1e-3 * L:
        notes.append(f"the BeamDyn axis is {bd.length_m:.2f} m long, the ElastoDyn blade {L:.2f} m: stations at eta x {L:.2f} m")
    # the deck's mu per strain (BeamDyn order): bending about x_l (edgewise) mu4, about y_l (flapwise) mu5, torsion mu6
    mu = bd.mu
    twist = bd.twist_at(x / L) + np.interp(x, xs, theta)
    return BladeBeamSections(x, twist, m.arithmetic(mass), K, J, float(mu[4]), float(mu[3]), float(mu[5]),
                             "beamdyn", tuple(notes))


def blade_beam_sections(turbine, n_elements: int, flap_hz: float, edge_hz: float, extra_nodes_m=(),
                        source: str = "auto") -> BladeBeamSections:
    """Uniform elements, plus nodes at extra_nodes_m (e.g. the damper at x0) if not on the grid.
    source: 'auto' (BeamDyn if the turbine has one, else the report's table if it fits the deck,
    else ElastoDyn with defaults) or one of them by name."""
    if source not in SECTION_SOURCES:
        raise ModelInputError(f"sections = {source!r} is not one of {', '.join(SECTION_SOURCES)}")
    x = _grid(turbine.blade_length_m, n_elements, extra_nodes_m)
    bd = getattr(turbine, "beamdyn", None)
    deck = turbine.deck.blades[0]
    if source == "auto":
        source = "beamdyn" if bd is not None else ("report" if _report_matches(deck) else "elastodyn")
    if source == "beamdyn":
        if bd is None:
            raise ModelInputError("sections = 'beamdyn' needs a BeamDyn deck (--beamdyn FILE)")
        return _from_beamdyn(turbine, x, bd)
    if source == "report":
        if not _report_matches(deck):
            raise ModelInputError("sections = 'report': the NREL report's Table 2-1 does not match this deck's stations")
        return _from_report(turbine, x, flap_hz, edge_hz)
    return _from_elastodyn(turbine, x, flap_hz, edge_hz)
