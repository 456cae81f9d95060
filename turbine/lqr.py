"""LQR design with python-control (paper Section 4.4, Eq. 35-36, 50).

The design model (A, B) comes from whichever model designs the controller; this module only
knows matrices. u = -K x minimises int x'Qx + u'Ru dt; the paper uses Q = I(24), R = 1e-10 I(4).
"""
from __future__ import annotations

from dataclasses import dataclass

import control as ct
import numpy as np

from .constants import PAPER_LQR_ALPHA, PAPER_LQR_BETA
from .errors import ModelInputError

__all__ = ["LQRDesign", "lqr_design", "riccati_residual"]


@dataclass(frozen=True)
class LQRDesign:
    gain: np.ndarray          # K (m x n)
    riccati: np.ndarray       # S (n x n)
    closed_loop_eigs: np.ndarray
    Q: np.ndarray
    R: np.ndarray


def riccati_residual(A, B, Q, R, S) -> float:
    """||A'S + SA - S B R^-1 B' S + Q|| / ||Q||: zero for the exact continuous-time solution."""
    res = A.T @ S + S @ A - S @ B @ np.linalg.solve(R, B.T @ S) + Q
    return float(np.linalg.norm(res) / np.linalg.norm(Q))


def lqr_design(A: np.ndarray, B: np.ndarray, Q: np.ndarray | None = None, R: np.ndarray | None = None,
               alpha: float = PAPER_LQR_ALPHA, beta: float = PAPER_LQR_BETA) -> LQRDesign:
    """Continuous LQR (python-control, method='scipy': accurate for R = 1e-10, unlike slycot)."""
    n, m = B.shape
    Q = alpha * np.eye(n) if Q is None else np.asarray(Q, dtype=float)
    R = beta * np.eye(m) if R is None else np.asarray(R, dtype=float)
    if alpha <= 0 or beta <= 0:
        raise ModelInputError(f"LQR weights alpha = {alpha:g}, beta = {beta:g} must be > 0")
    K, S, E = ct.lqr(A, B, Q, R, method="scipy")
    K = np.asarray(K)
    if not np.all(np.isfinite(K)):
        raise ModelInputError("LQR design failed: the gain is not finite (is the design model stabilisable?)")
    return LQRDesign(K, np.asarray(S), np.asarray(E), Q, R)
