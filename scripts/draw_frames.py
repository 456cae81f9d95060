"""Draw docs/frames.png: a blade section in the frames of turbine/frames.py.

Usage: python scripts/draw_frames.py [docs/frames.png]
"""
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from turbine.frames import chord_axis, flap_axis


def _section(beta, chord=1.0, t=0.18):
    """A symmetric NACA-like section, leading edge toward +chord axis, in (in, out) coordinates."""
    s = np.linspace(0, 1, 200)
    half = 5 * t * (0.2969 * np.sqrt(s) - 0.1260 * s - 0.3516 * s**2 + 0.2843 * s**3 - 0.1015 * s**4)
    xc = np.concatenate([s, s[::-1]]) * chord
    yc = np.concatenate([half, -half[::-1]]) * chord
    # chord coordinate measured from the trailing edge toward the leading edge, centred at 1/4 chord
    a = (chord - xc) - 0.75 * chord
    c, f = np.array(chord_axis(beta)), np.array(flap_axis(beta))
    pts = a[:, None] * c[None, :] + yc[:, None] * f[None, :]
    return pts[:, 0], pts[:, 1]


def main(path="docs/frames.png"):
    beta = math.radians(13.3)
    fig, ax = plt.subplots(figsize=(8.2, 6.0))
    x, y = _section(beta, chord=2.6)
    # plot with out-of-plane (downwind) pointing down the page: wind comes from the top
    ax.fill(x, -y, color="0.85", ec="k", lw=1.2)
    c, f = np.array(chord_axis(beta)), np.array(flap_axis(beta))

    def arrow(v, start=(0.0, 0.0), color="k", label="", lw=2.0, off=(0.0, 0.0), **kw):
        sx, sy = start
        ax.annotate("", xy=(sx + v[0], -(sy + v[1])), xytext=(sx, -sy),
                    arrowprops=dict(arrowstyle="-|>", color=color, lw=lw, **kw))
        if label:
            ax.text(sx + v[0] + off[0], -(sy + v[1]) + off[1], label, color=color, fontsize=10)

    arrow(2.2 * np.array([1.0, 0.0]), color="tab:blue", label="in-plane $e_{in}$\n(direction of rotation)",
          off=(-0.6, -0.45))
    arrow(2.2 * np.array([0.0, 1.0]), color="tab:blue", label="out-of-plane $e_{out}$ (downwind, X)",
          off=(-1.0, -0.3))
    arrow(1.6 * c, color="tab:red", label="chord (edgewise axis), $(\\cos\\beta, -\\sin\\beta)$", off=(0.05, 0.08))
    arrow(1.3 * f, color="tab:red", label="flapwise axis $(\\sin\\beta, \\cos\\beta)$", off=(-2.3, 0.0))
    # the twist angle between e_in and the chord
    th = np.linspace(0, beta, 30)
    ax.plot(1.2 * np.cos(th), 1.2 * np.sin(th), "k-", lw=0.8)
    ax.text(1.3, -0.05, "$\\beta$ toward feather\n(leading edge upwind)", fontsize=9)
    # loads
    arrow(np.array([0.0, 0.9]), start=(-1.6, -1.3), color="tab:green", label="$p_N$ (thrust)", off=(-0.75, 0.2))
    arrow(np.array([0.9, 0.0]), start=(-3.0, 1.7), color="tab:green", label="$p_T$ (drives the rotor)",
          off=(-1.5, -0.28))
    ax.annotate("wind", xy=(-2.2, -0.1), xytext=(-2.2, 1.4), ha="center",
                arrowprops=dict(arrowstyle="-|>", color="0.4", lw=1.5), color="0.4")
    # deflection under a downwind load: compliance C = c c^T / k_e + f f^T / k_f, k_f < k_e
    ke, kf = 4.0, 1.0
    C = np.outer(c, c) / ke + np.outer(f, f) / kf
    u = C @ np.array([0.0, 1.0])
    arrow(1.7 * u / np.linalg.norm(u), color="tab:purple",
          label="deflection under $F_{out}$:\n$u_{in}/F_{out} = \\sin\\beta\\cos\\beta\\,(1/k_f - 1/k_e) > 0$",
          off=(0.15, -0.1), ls="--")
    ax.text(1.05, 0.62, "LE", fontsize=9)
    ax.text(-1.25, -0.28, "TE", fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlim(-3.2, 3.6)
    ax.set_ylim(-2.9, 1.8)
    ax.axis("off")
    ax.set_title("Blade section seen from the tip (radial axis $e_r$ out of the page, toward the viewer),\n"
                 "frames of turbine/frames.py; angles as the OpenFAST decks (StrcTwst, BlTwist, BlPitch)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)


if __name__ == "__main__":
    main(*sys.argv[1:])
