"""PNG figures (matplotlib, Agg), written atomically."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .output import atomic_path  # noqa: E402

__all__ = ["plot_loads"]


def plot_loads(path, t, in_plane, out_of_plane, title: str, window_s: float | None = None) -> None:
    """Blade 1 generalized loads vs time, like the paper's Fig. 8."""
    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    sel = slice(None) if window_s is None else (t >= t[-1] - window_s)
    ax[0].plot(t[sel], out_of_plane[sel], lw=0.7)
    ax[0].set_ylabel("out-of-plane load (N)")
    ax[1].plot(t[sel], in_plane[sel], lw=0.7, color="C1")
    ax[1].set_ylabel("in-plane load (N)")
    ax[1].set_xlabel("time (s)")
    ax[0].set_title(title)
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
