"""Degrees of freedom of the reduced model, in the paper's order (Eq. 23-27, docs/model.md §2)."""
from __future__ import annotations

import numpy as np

from turbine.result import ACTUATOR_NAMES, DOF_NAMES, UNCONTROLLED_DOF_NAMES

__all__ = ["ALL_DOFS", "UNCONTROLLED_DOFS", "ACTUATORS", "dof_index", "active_dofs",
           "Q_IN", "D", "QN_IN", "DN_IN", "Q_OUT", "QN_OUT"]

ALL_DOFS = DOF_NAMES
UNCONTROLLED_DOFS = UNCONTROLLED_DOF_NAMES
ACTUATORS = ACTUATOR_NAMES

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
