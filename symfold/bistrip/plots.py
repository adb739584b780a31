"""Figures of bistrip solutions: crease and strips in 3D, κ(s) and τ(s) (PNG via matplotlib)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from symfold.atomic import write_atomically


def _draw_mode(fig, grid_spec, result, title):
    """Crease + strips in 3D (top) and κ, τ along s (bottom)."""
    ax = fig.add_subplot(grid_spec[0], projection="3d")
    xyz = result.crease_xyz
    for vertices, colour in zip(result.strips, ("tab:orange", "tab:green")):
        ax.plot_surface(vertices[..., 0], vertices[..., 1], vertices[..., 2], color=colour, alpha=0.45,
                        linewidth=0, shade=False)
    # the strips' crease row (j = 0) samples the crease 4x finer than the mesh points
    line = result.strips[0][:, 0, :] if result.strips else xyz
    ax.plot(line[:, 0], line[:, 1], line[:, 2], color="tab:blue", lw=2)
    span = np.ptp(np.concatenate([xyz] + [v.reshape(-1, 3) for v in result.strips]), axis=0).max() / 2
    centre = xyz.mean(axis=0)
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        setter(c - span, c + span)
    ax.set_box_aspect((1, 1, 1), zoom=1.45)  # equal scales; fill the panel
    ax.view_init(elev=28, azim=-60)
    ax.set_axis_off()
    flag = " — surfaces intersect" if result.surfaces_intersect else ""
    ax.set_title(f"{title}\nN0 = {tuple(result.applied_force)}, τ ends {result.torsion_ends}{flag}", fontsize=8)
    ax2 = fig.add_subplot(grid_spec[1])
    stations = np.linspace(result.s[0], result.s[-1], 8 * (result.s.size - 1) + 1)
    fields = result.states_at(stations)  # the solver's own interpolant between the mesh points
    ax2.plot(stations, fields[0], label="κ")
    ax2.plot(stations, fields[2], label="τ")
    ax2.axhline(0, color="0.7", lw=0.5)
    ax2.set_xlabel("s", fontsize=8)
    ax2.tick_params(labelsize=7)
    ax2.legend(fontsize=7)


def plot_results(results, titles, path: Path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.gridspec import GridSpec

    def draw(target):
        columns = min(3, len(results))
        rows = (len(results) + columns - 1) // columns
        fig = plt.figure(figsize=(4.2 * columns, 5.2 * rows))
        grid = GridSpec(2 * rows, columns, height_ratios=[2.2, 1] * rows, figure=fig)
        for index, (result, title) in enumerate(zip(results, titles)):
            r, c = divmod(index, columns)
            _draw_mode(fig, (grid[2 * r, c], grid[2 * r + 1, c]), result, title)
        fig.tight_layout()
        fig.savefig(target, dpi=110, format="png")
        plt.close(fig)

    write_atomically(path, draw)

