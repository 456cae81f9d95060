"""PNG figures (matplotlib, Agg), written atomically."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .output import atomic_path  # noqa: E402

__all__ = ["plot_loads", "plot_comparison", "plot_spectra", "plot_campbell", "plot_sweep"]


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


def plot_comparison(path, runs: dict, dof: str, title: str, window_s: float = 100.0,
                    models=("reduced", "multibody")) -> None:
    """One panel per case: `dof` of each model present over the last window_s seconds."""
    labels = [k for k in runs if any(m in runs[k] and dof in runs[k][m].dof_names for m in models)]
    if not labels:
        return
    fig, ax = plt.subplots(len(labels), 1, figsize=(10, 2.2 * len(labels) + 0.6), sharex=True, squeeze=False)
    for a, lab in zip(ax[:, 0], labels):
        for j, model in enumerate(models):
            style = dict(lw=0.8, alpha=1.0 if j == 0 else 0.75)
            r = runs[lab].get(model)
            if r is not None and dof in r.dof_names:
                sel = r.t >= r.t[-1] - window_s
                a.plot(r.t[sel], r.dof(dof)[sel], label=model, **style)
        a.set_ylabel(f"{lab}\n{dof} (m)")
        a.grid(alpha=0.3)
        a.legend(loc="upper right", fontsize=7)
    ax[0, 0].set_title(title)
    ax[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=100, format="png")
    plt.close(fig)


def plot_spectra(path, runs: dict, dof: str, title: str) -> None:
    """One panel per case with both models: the Hann-windowed amplitude spectrum of `dof` to 2 Hz."""
    import numpy as np
    labels = [k for k in runs if "multibody" in runs[k] and "reduced" in runs[k]]
    if not labels:
        return
    fig, ax = plt.subplots(1, len(labels), figsize=(3.2 * len(labels) + 1, 3.2), squeeze=False, sharey=True)
    for a, lab in zip(ax[0], labels):
        for model in ("reduced", "multibody"):
            r = runs[lab][model]
            x = r.dof(dof) - np.mean(r.dof(dof))
            dt = r.t[1] - r.t[0]
            w = np.hanning(x.size)
            f = np.fft.rfftfreq(x.size, dt)
            a.semilogy(f, 2 * np.abs(np.fft.rfft(x * w)) / w.sum(), lw=0.7, label=model)
        a.set_xlim(0, 2.0)
        a.set_title(lab, fontsize=9)
        a.set_xlabel("frequency (Hz)")
        a.grid(alpha=0.3)
    ax[0, 0].set_ylabel(f"{dof} amplitude (m)")
    ax[0, 0].legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=100, format="png")
    plt.close(fig)


def plot_campbell(path, campbell: dict) -> None:
    """Blade and tower frequencies against rotor speed, both models, with the 1P, 3P, 6P lines."""
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    names = {"blade_in_plane_hz": "blade in-plane", "blade_out_of_plane_hz": "blade out-of-plane",
             "tower_side_side_hz": "tower side-side", "tower_fore_aft_hz": "tower fore-aft"}
    for k, (key, lab) in enumerate(names.items()):
        ax.plot(campbell["rpm"], campbell["reduced"][key], "-", color=f"C{k}", label=f"{lab} (reduced)")
        ax.plot(campbell["multibody_rpm"], campbell["multibody"][key], "o", color=f"C{k}", mfc="none",
                label=f"{lab} (multibody)")
    r = max(campbell["rpm"])
    for n in (1, 3, 6):
        ax.plot([0, r], [0, n * r / 60], ":", color="0.5", lw=0.8)
        ax.text(r, n * r / 60, f" {n}P", fontsize=8, va="center")
    ax.set_xlabel("rotor speed (rpm)")
    ax.set_ylabel("frequency (Hz)")
    ax.set_ylim(0, 1.6)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    ax.set_title("Campbell diagram: reduced (lines) and multibody (circles)")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)


def plot_sweep(path, df, param: str, stat: str = "reduction_tip_in_plane_p2p_m_pct", title: str = "") -> None:
    """Reduction vs one swept parameter: every seed as a dot, the seed mean as a line, per model."""
    import numpy as np
    col = f"param_{param}"
    d = df[(~df["baseline"].astype(bool)) & (~df["failed"].astype(bool))]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for k, (model, g) in enumerate(d.groupby("model")):
        x = g[col].astype(float).to_numpy()
        y = g[stat].to_numpy()
        ax.plot(x, y, "o", color=f"C{k}", alpha=0.45, ms=4)
        xs = np.unique(x)
        ax.plot(xs, [np.nanmean(y[x == v]) for v in xs], "-", color=f"C{k}", lw=1.8, label=f"{model} (seed mean)")
    ax.set_xlabel(param)
    ax.set_ylabel(stat.replace("_", " "))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title or f"{stat} vs {param}", fontsize=10)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
