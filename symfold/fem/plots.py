"""PNG figures of the shell results: mode shapes, the width study, load–shortening paths (written atomically)."""
from __future__ import annotations

import numpy as np

from symfold.atomic import write_atomically

COLOURS = {"overlaid": "tab:blue", "symmetric": "tab:orange", "other": "tab:gray"}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _triangles(elements: np.ndarray) -> np.ndarray:
    corners = np.asarray(elements)[:, :4] - 1
    return np.vstack([corners[:, [0, 1, 2]], corners[:, [0, 2, 3]]])


def plot_modes(result, path, count: int = 4, scale: float = 0.15):
    """The lowest ``count`` modes: both strips displaced by ``scale`` R at the largest displacement."""
    from symfold.fem.mesh import origami_mesh

    plt = _pyplot()
    grid = origami_mesh(result.radius, result.arc_angle_deg, result.width, *result.mesh, result.elements)
    n = grid.strip_nodes
    tri_a = _triangles(grid.elements_a)
    shown = list(zip(result.modes, result.shapes))[:count]

    def draw(target):
        fig = plt.figure(figsize=(4.2 * max(len(shown), 1), 4.2))
        for k, (mode, (xyz, u_a, u_b)) in enumerate(shown):
            ax = fig.add_subplot(1, len(shown), k + 1, projection="3d")
            for u, colour, offset in ((u_a, "tab:blue", 0), (u_b, "tab:orange", n)):
                p = xyz[offset:offset + n] + scale * result.radius * u
                ax.plot_trisurf(p[:, 0], p[:, 1], p[:, 2], triangles=tri_a, color=colour, alpha=0.55, linewidth=0)
            reduced = "" if mode.reduced_load_coefficient is None else f"\nreduced {mode.reduced_load_coefficient:.4f}"
            ax.set_title(f"mode {mode.index}: {mode.kind}\nc = {mode.load_coefficient:.4f}{reduced}", fontsize=9)
            ax.set_box_aspect((2, 1.2, 0.8))
            ax.set_axis_off()
        fig.suptitle(f"shell buckling modes, ω κg = {result.width / result.radius:.4g}, θ = {result.arc_angle_deg:g}° "
                     f"(strip A blue, strip B orange)", fontsize=10)
        fig.tight_layout()
        fig.savefig(target, dpi=110, format="png")
        plt.close(fig)

    return write_atomically(path, draw)


def plot_width_sweep(sweep, path):
    """c against ω κg with the fits to ω → 0 and the reduced model's c at ω = 0."""
    plt = _pyplot()

    def draw(target):
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        w = np.asarray(sweep.widths)
        fine = np.linspace(0.0, w.max(), 200)
        for kind, values in sweep.load_coefficients.items():
            colour = COLOURS[kind]
            ax.plot(w, values, "o", color=colour, label=f"{kind}: CalculiX shells")
            fit = sweep.extrapolation[kind].get("fit")
            if fit:
                ax.plot(fine, np.polyval(fit, fine), "-", color=colour, lw=1,
                        label=f"{kind}: fit, c(0) = {sweep.extrapolation[kind]['value']:.4f}")
            if kind in sweep.reduced:
                ax.plot([0.0], [sweep.reduced[kind]], "*", color=colour, ms=13, mec="k",
                        label=f"{kind}: symfold buckle {sweep.reduced[kind]:.4f}")
        ax.set_xlabel("ω κg (strip width × geodesic curvature)")
        ax.set_ylabel("c = P / (π D ω κg²)")
        ax.set_xlim(left=-0.01)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        ax.set_title(f"width study, θ = {sweep.arc_angle_deg:g}°, h/ω = {sweep.thickness_ratio:.3g}, "
                     f"ν = {sweep.poisson:g}", fontsize=10)
        fig.tight_layout()
        fig.savefig(target, dpi=120, format="png")
        plt.close(fig)

    return write_atomically(path, draw)


def plot_paths(results, path):
    """Load–shortening curves of the shell runs and of `symfold path` (Fig. 5a analog)."""
    plt = _pyplot()

    def draw(target):
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        for r in results:
            colour = COLOURS.get(r.mode, "k")
            label = f"{r.mode}: shells, ω κg = {r.width / r.radius:.3g}"
            ax.plot(r.shortening, r.load_coefficient, "-", color=colour, label=label,
                    alpha=1.0 if r.width / r.radius < 0.1 else 0.6)
            if r.reduced:
                ax.plot(r.reduced["shortening"], r.reduced["load_coefficient"], "--", color=colour, lw=1,
                        label=f"{r.mode}: symfold path (ω → 0)")
        ax.set_xlabel("end shortening δy κg")
        ax.set_ylabel("c = P / (π D ω κg²)")
        floors = [r.linear_buckling_load_coefficient for r in results]
        floors += [r.reduced["critical_load_coefficient"] for r in results if r.reduced]
        ax.set_ylim(bottom=0.85 * min(floors), top=1.05 * max(float(np.max(r.load_coefficient)) for r in results))
        ax.grid(alpha=0.3)
        handles, labels = ax.get_legend_handles_labels()
        unique = dict(zip(labels, handles))
        ax.legend(unique.values(), unique.keys(), fontsize=7)
        fig.tight_layout()
        fig.savefig(target, dpi=120, format="png")
        plt.close(fig)

    return write_atomically(path, draw)
