"""Figures of the buckling and path results (PNG via matplotlib)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from symfold.atomic import write_atomically


def plot_shapes(results, path: Path):
    """PNG of κn(s)/max|κn| and τ(s)/max|κn| for each result (the paper's Fig. 5b analog)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def draw(target):
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
        for r in results:
            scale = float(max(abs(r.normal_curvature).max(), 1e-300))
            s = r.s / (math.radians(r.arc_angle_deg))
            axes[0].plot(s, r.normal_curvature / scale, label=f"{r.mode} (c = {r.load_coefficient:.4f})")
            axes[1].plot(s, r.torsion / scale, label=r.mode)
        axes[0].set_title("normal curvature κn / max|κn|")
        axes[1].set_title("torsion τ / max|κn|")
        for ax in axes:
            ax.set_xlabel("s / (arc length)")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
        fig.suptitle(f"crease at buckling, arc angle {results[0].arc_angle_deg:g}°")
        fig.tight_layout()
        fig.savefig(target, dpi=120, format="png")
        plt.close(fig)

    write_atomically(path, draw)



def plot_paths(paths, filename, critical_loads: dict | None = None):
    """Load coefficient against shortening for each mode, loading and unloading (Fig. 5a analog)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = {"overlaid": "tab:blue", "symmetric": "tab:orange"}
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for path in paths:
        colour = colours.get(path.mode, None)
        d, c, stable = path.shortening, path.load_coefficient, path.stable
        ax.plot(d, np.where(stable, c, np.nan), "-", color=colour, label=f"{path.mode}: loading (stable)")
        if not np.all(stable):
            ax.plot(d, np.where(stable, np.nan, c), ":", color=colour, label=f"{path.mode}: unstable")
        if path.unloading:
            du = np.array([p.shortening for p in path.unloading])
            cu = np.array([p.load_coefficient for p in path.unloading])
            ax.plot(du, cu, "o", color=colour, ms=3.5, mfc="none", markevery=max(1, len(du) // 20),
                    label=f"{path.mode}: unloading")
        away = path.first_inadmissible_step_away_from_ends
        if away is not None:
            ax.axvline(path.points[away].shortening, color=colour, lw=0.8, ls="-.",
                       label=f"{path.mode}: generators cross inside a strip")
        for special in path.limit_points + tuple(b for b in path.bifurcations
                                                 if b["kind"] != "bifurcation_from_trivial_branch"):
            ax.plot(special["parameter"], special["load"], "kx")
        critical = (critical_loads or {}).get(path.mode)
        if critical is not None:
            ax.plot([0.0], [critical], marker="^", color="red", ms=9, ls="none")
    if critical_loads:
        ax.plot([], [], marker="^", color="red", ls="none", label="critical load (symfold buckle)")
    ax.set_xlabel(r"end shortening $\delta y$ [$1/\kappa_g$]")
    ax.set_ylabel(r"load coefficient $c$,  $P = c\,\pi D\omega\kappa_g^2$")
    ax.set_xlim(left=-0.02 * max(float(np.max(p.shortening)) for p in paths))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(filename, dpi=150)
    plt.close(fig)

