"""`ccatmd bem`: the steady BEM of the rotor (power, thrust, Cp, Ct) at one wind speed.

Exit status: 0 computed; 2 bad input; 3 the BEM iteration did not converge.
"""
from __future__ import annotations

from turbine.errors import check_range

from . import options
from .exit_codes import EXIT_OK

__all__ = ["add_parser", "run", "show"]


def add_parser(sub) -> None:
    p = sub.add_parser("bem", help="steady BEM of the rotor")
    # the BEM uses the deck's aerodynamics only: no mode-shape or BeamDyn blade options
    options.add_turbine(p, mode_shapes=False, beamdyn=False)
    options.add_json(p)
    g = p.add_argument_group("wind and aerodynamics")
    options.add_wind(g, default=None, required=True, help="wind speed at the hub [m/s] (required)")
    options.add_pitch(g, "blade pitch")
    options.add_shear(g)
    g.add_argument("--sectors", type=int, default=None,
                   help="azimuth sectors the loads are averaged over, 1..360 (default 8 with shear, 1 without; "
                        "shear needs at least 2)")
    g.add_argument("--correction", default="spera", choices=("spera", "buhl"),
                   help="high-thrust correction: Glauert/Spera a_c = 0.2 (default, Hansen) or Buhl (AeroDyn)")
    g.add_argument("--deck-geometry", action="store_true",
                   help="include the deck's precone and shaft tilt (default: a vertical rotor, as the paper's)")
    p.set_defaults(run=run, show=show)


def run(args) -> tuple[int, dict]:
    from turbine.bem import steady_rotor
    from turbine.loads import aero_for, steady_pitch_deg
    tb = options.turbine_from(args)
    check_range("--wind", args.wind, 0.0, None, "m/s", lo_open=True)
    pitch = steady_pitch_deg(args.wind, tb) if args.pitch is None else check_range("--pitch", args.pitch, -10.0,
                                                                                    90.0, "deg")
    rpm = options.rotor_speed(args)
    geo = dict(precone_deg=-tb.deck.precone_deg, tilt_deg=-tb.deck.shaft_tilt_deg) if args.deck_geometry else {}
    alpha = options.shear(args)
    sectors = args.sectors if args.sectors is not None else (8 if alpha else 1)
    check_range("--sectors", sectors, 2 if alpha else 1, 360, hint="--shear needs at least 2" if alpha else "")
    inflow = {"shear_exponent": alpha, "n_sector": int(sectors)}
    if alpha:
        inflow["hub_height_m"] = tb.operating.hub_height_m
    r = steady_rotor(aero_for(tb), args.wind, rpm, pitch, correction=args.correction, **geo, **inflow)
    return EXIT_OK, {"wind_m_s": args.wind, "pitch_deg": pitch, "rpm": rpm, "correction": args.correction,
                     "geometry": geo or "vertical rotor (paper)", **inflow, **r}


def show(out) -> None:
    print(f"U = {out['wind_m_s']:g} m/s, {out['rpm']:g} rpm, pitch {out['pitch_deg']:g} deg: "
          f"P = {out['power_W'] / 1e3:.0f} kW, T = {out['thrust_N'] / 1e3:.0f} kN, "
          f"Cp = {out['cp']:.4f}, Ct = {out['ct']:.4f}, TSR = {out['tsr']:.2f}")
