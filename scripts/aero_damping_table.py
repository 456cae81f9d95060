"""The README's aerodynamic-damping table: one rotating blade (12.1 rpm), structural damping of
the reduced model plus the BEM loads linearized in the section velocities (turbine/aero_damping.py),
at the paper's fixed pitch and at the NREL schedule. Prints Markdown rows.
Run:  python scripts/aero_damping_table.py"""
from turbine import load_turbine
from turbine.aero_damping import blade_mode_damping, modal_aero_damping, section_load_derivatives
from turbine.loads import aero_for, steady_pitch_deg


def main():
    tb = load_turbine()
    aero = aero_for(tb)
    s = blade_mode_damping(tb.blade, None, 12.1)
    print(f"structural: edge {100 * s['edge']['damping_ratio']:.2f} %, flap {100 * s['flap']['damping_ratio']:.2f} %")
    for wind in (8.0, 12.0, 18.0):
        for pitch in sorted({0.0, steady_pitch_deg(wind)}):
            d = blade_mode_damping(tb.blade, modal_aero_damping(tb.blade, section_load_derivatives(aero, wind, 12.1, pitch)),
                                   12.1)
            print(f"| {wind:g} m/s | {pitch:g}° | {100 * d['edge']['damping_ratio']:.2f} % | "
                  f"{d['edge']['flap_content']:+.2f} | {100 * d['flap']['damping_ratio']:.1f} % |")


if __name__ == "__main__":
    main()
