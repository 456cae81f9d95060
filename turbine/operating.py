"""The turbine-specific numbers the code needs beyond the decks: rated rotor speed and wind,
cut-in / cut-out, rated power, hub height, the tower frequencies the nacelle springs are tuned
to, and the steady pitch schedule; one OperatingData per turbine, with the source of each number.

- The NREL 5 MW: the report's values (turbine/constants.py, which cites its tables).
- A packaged turbine folder with an ``operating.json`` (the IEA 15 MW: turbine/data/iea15mw/):
  the values and sources it states.
- Any other deck: derived from the deck and said so: rated speed = ElastoDyn RotSpeed, hub
  height = TowerHt + Twr2Shft, tower frequencies by Rayleigh's quotient of the ElastoDyn tower
  (its first mode shapes, the rotor and nacelle as a top mass), pitch 0 (no rated power known),
  cut-in 3 / cut-out 25 m/s (IEC 61400-1's usual envelope).

What the file lacks is derived the same way. A pitch schedule the file does not give, with a
rated power, comes from the BEM of the loads (turbine/loads.py: the pitch that holds rated power
at rated speed). The tower frequencies from the deck are rough: for the NREL 5 MW Rayleigh gives
0.346 / 0.340 Hz against the report's full-system FAST 0.324 / 0.312 Hz (+7 / +9 %).
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import constants as C
from .errors import DeckError

__all__ = ["OperatingData", "operating_data", "rayleigh_tower_hz"]


@dataclass(frozen=True)
class OperatingData:
    name: str
    rated_rotor_speed_rpm: float
    rated_wind_m_s: float
    cut_in_wind_m_s: float
    cut_out_wind_m_s: float
    rated_power_w: float | None
    hub_height_m: float
    tower_fore_aft_hz: float
    tower_side_side_hz: float
    region3_pitch_deg: tuple = ()     # ((wind m/s, pitch deg), ...) above rated; () -> pitch 0
    sources: dict = field(default_factory=dict)

    def steady_pitch_deg(self, wind_m_s: float) -> float:
        if wind_m_s <= self.rated_wind_m_s or not self.region3_pitch_deg:
            return 0.0
        u, p = np.array(self.region3_pitch_deg).T
        return float(np.interp(wind_m_s, u, p))


def rayleigh_tower_hz(deck, direction: str = "fa") -> float:
    """First tower frequency [Hz] by Rayleigh's quotient with the ElastoDyn shape (TwFAM1Sh /
    TwSSM1Sh), the tower's distributed mass and stiffness, and hub + nacelle + three blades as a
    point mass at the top (the tower from TowerBsHt to TowerHt, clamped at its base)."""
    tw = deck.tower
    H = deck.tower_height_m - deck.tower_base_height_m
    z = np.linspace(0.0, H, 4001)
    shape = tw.fa1_shape if direction == "fa" else tw.ss1_shape
    c = np.array((0.0, 0.0, *shape))
    phi = np.polynomial.polynomial.polyval(z / H, c)
    d2 = np.polynomial.polynomial.polyval(z / H, np.polynomial.polynomial.polyder(c, 2)) / H**2
    ei = np.interp(z, tw.height_fraction * H, tw.fa_stiffness if direction == "fa" else tw.ss_stiffness)
    mu = np.interp(z, tw.height_fraction * H, tw.mass_per_length)
    L = deck.tip_radius_m - deck.hub_radius_m
    blades = sum(float(np.trapezoid(b.mass_per_length, b.span_fraction * L)) for b in deck.blades)
    top = deck.hub_mass_kg + deck.nacelle_mass_kg + blades
    k = np.trapezoid(ei * d2**2, z)
    m = np.trapezoid(mu * phi**2, z) + top * phi[-1] ** 2
    return float(np.sqrt(k / m) / (2 * np.pi))


def _rayleigh_note(deck) -> str:
    note = "Rayleigh's quotient of the ElastoDyn tower (turbine/operating.py)"
    if deck.tower_base_height_m > 0:
        note += (f", clamped at TowerBsHt = {deck.tower_base_height_m:g} m: the substructure below (SubDyn) is not "
                 f"in the ElastoDyn deck, so this is an upper bound of the full system's frequency")
    return note


def _nrel() -> OperatingData:
    src = "NREL report (Jonkman et al. 2009, NREL/TP-500-38060)"
    return OperatingData("NREL 5 MW", C.NREL_RATED_ROTOR_SPEED_RPM, C.NREL_RATED_WIND_M_S, C.NREL_CUT_IN_WIND_M_S,
                         C.NREL_CUT_OUT_WIND_M_S, 5e6, C.NREL_HUB_HEIGHT_M, C.NREL_TOWER_FA_HZ, C.NREL_TOWER_SS_HZ,
                         C.NREL_REGION3_PITCH_DEG,
                         {"all": src + ": Table 1-1 (speeds, hub height), Table 7-1 (pitch), Table 9-1 (tower, FAST)"})


def _find_file(main: Path) -> Path | None:
    for folder in (main.parent, *main.parents[:3]):
        f = folder / "operating.json"
        if f.is_file():
            return f
    return None


def operating_data(deck) -> OperatingData:
    main = Path(deck.path)
    f = _find_file(main)
    if f is None and "NRELOffshrBsline5MW" in main.name:
        return _nrel()
    derived = {"rated_rotor_speed_rpm": (deck.rotor_speed_rpm, "ElastoDyn RotSpeed"),
               "hub_height_m": (deck.tower_height_m + deck.twr2shft_m, "ElastoDyn TowerHt + Twr2Shft"),
               "tower_fore_aft_hz": (None, _rayleigh_note(deck)),
               "tower_side_side_hz": (None, _rayleigh_note(deck)),
               "cut_in_wind_m_s": (3.0, "IEC 61400-1's usual envelope (assumed)"),
               "cut_out_wind_m_s": (25.0, "IEC 61400-1's usual envelope (assumed)"),
               "rated_wind_m_s": (float("inf"), "not known: no pitch schedule"),
               "rated_power_w": (None, "not known")}
    data, sources, name = {}, {}, main.stem
    if f is not None:
        try:
            raw = json.loads(f.read_text())
        except (OSError, ValueError) as e:
            raise DeckError(f, "operating.json", f"cannot be read ({e})") from None
        name = raw.get("name", name)
        for k, v in raw.get("values", {}).items():
            if k not in derived and k != "region3_pitch_deg":
                raise DeckError(f, k, f"is not one of {', '.join(list(derived) + ['region3_pitch_deg'])}")
            val = v.get("value") if isinstance(v, dict) else v
            if k == "region3_pitch_deg":
                ok = isinstance(val, list) and all(isinstance(r, list) and len(r) == 2 for r in val)
                if not ok:
                    raise DeckError(f, k, "must be a list of [wind m/s, pitch deg] pairs")
            elif not (isinstance(val, (int, float)) and not isinstance(val, bool) and np.isfinite(val) and val > 0):
                raise DeckError(f, k, f"value {val!r} must be a positive number")
            data[k] = val
            sources[k] = v.get("source", str(f)) if isinstance(v, dict) else str(f)
    for k, (v, how) in derived.items():
        if k not in data:
            data[k] = rayleigh_tower_hz(deck, "fa" if "fore" in k else "ss") if k.startswith("tower") else v
            sources[k] = how
    pitch = tuple(tuple(p) for p in data.pop("region3_pitch_deg", ()))
    return OperatingData(name, float(data["rated_rotor_speed_rpm"]), float(data["rated_wind_m_s"]),
                         float(data["cut_in_wind_m_s"]), float(data["cut_out_wind_m_s"]),
                         None if data["rated_power_w"] is None else float(data["rated_power_w"]),
                         float(data["hub_height_m"]), float(data["tower_fore_aft_hz"]),
                         float(data["tower_side_side_hz"]), pitch, sources)
