"""Degrees of freedom of the reduced model, in the paper's order (Eq. 23-27, MODEL.md §2)."""
from __future__ import annotations

import numpy as np

__all__ = ["ALL_DOFS", "UNCONTROLLED_DOFS", "ACTUATORS", "dof_index", "active_dofs",
           "Q_IN", "D", "QN_IN", "DN_IN", "Q_OUT", "QN_OUT"]

ALL_DOFS = ("q1_in", "d1", "q2_in", "d2", "q3_in", "d3", "qn_in", "dn_in",
            "q1_out", "q2_out", "q3_out", "qn_out")
"""12 DOFs: blade in-plane tip q_i,in and damper d_i (relative, in-plane), nacelle side-to-side
qn_in and its damper dn_in (relative), blade out-of-plane tips, nacelle fore-aft. [m]"""

UNCONTROLLED_DOFS = ("q1_in", "q2_in", "q3_in", "qn_in", "q1_out", "q2_out", "q3_out", "qn_out")
"""8 DOFs of the uncontrolled model: the 12 less the dampers (the appendix's Eq. 52 order)."""

ACTUATORS = ("ua1", "ua2", "ua3", "uan")
"""Actuator forces [N] between damper and structure, Eq. 28."""

Q_IN = np.array([0, 2, 4])
D = np.array([1, 3, 5])
QN_IN = 6
DN_IN = 7
Q_OUT = np.array([8, 9, 10])
QN_OUT = 11


def dof_index(name: str) -> int:
    return ALL_DOFS.index(name)


def active_dofs(with_dampers: bool) -> np.ndarray:
    """Indices into ALL_DOFS of the DOFs a configuration integrates."""
    names = ALL_DOFS if with_dampers else UNCONTROLLED_DOFS
    return np.array([ALL_DOFS.index(n) for n in names], dtype=np.int64)
