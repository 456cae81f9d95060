"""The paper's reported results (Fitzgerald & Basu 2014, Section 6; restated in docs/model.md §8).

Reductions of the blade in-plane tip response vs the uncontrolled blade unless the key says
otherwise, in percent; forces in N. All at 12.1 rpm, 600 s, dampers at 0.75 L, mass ratio 3 %.
"""
from __future__ import annotations

__all__ = ["PAPER_CASES", "PAPER_RESULTS"]

PAPER_CASES = (
    # (label, device, tension [N], wind [m/s], TI)
    ("12_none", "none", 0.0, 12.0, 0.10),
    ("12_tmd", "tmd", 0.0, 12.0, 0.10),
    ("12_atmd", "atmd", 0.0, 12.0, 0.10),
    ("12_ccatmd100", "ccatmd", 100e3, 12.0, 0.10),
    ("12_ccatmd200", "ccatmd", 200e3, 12.0, 0.10),
    ("18_none", "none", 0.0, 18.0, 0.30),
    ("18_tmd", "tmd", 0.0, 18.0, 0.30),
    ("18_atmd", "atmd", 0.0, 18.0, 0.30),
    ("18_ccatmd200", "ccatmd", 200e3, 18.0, 0.30),
)
"""The paper's cases; the ATMD runs are there for its 'vs ATMD' comparisons."""

PAPER_RESULTS = {
    "12_tmd": {"p2p_reduction_pct": 22.5},   # 'up to 22.5 %'; peak and std not reduced
    "12_ccatmd100": {"p2p_reduction_pct": 36.0, "p2p_vs_tmd_pct": 24.0, "peak_reduction_pct": 15.0,
                     "std_reduction_pct": 23.0, "p2p_vs_atmd_pct": 29.0, "peak_force_N": 10e3,
                     "out_of_plane_p2p_reduction_pct": 20.0},
    "12_ccatmd200": {"p2p_reduction_pct": 41.0, "p2p_vs_tmd_pct": 38.0, "peak_reduction_pct": 10.0,
                     "std_reduction_pct": 34.0, "p2p_vs_atmd_pct": 43.0, "peak_force_N": 5e3,
                     "out_of_plane_p2p_reduction_pct": 23.0},
    "18_tmd": {"p2p_reduction_pct": 46.0, "peak_reduction_pct": 8.0},
    "18_ccatmd200": {"p2p_reduction_pct": 67.0, "p2p_vs_tmd_pct": 33.0, "peak_reduction_pct": 15.0,
                     "std_reduction_pct": 36.0, "p2p_vs_atmd_pct": 25.0, "out_of_plane_p2p_reduction_pct": 29.0},
}
