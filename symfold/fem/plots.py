"""PNG figures of the shell results: mode shapes, the width study, load–shortening paths (symfold.plotting style)."""
from __future__ import annotations

import numpy as np

from symfold import plotting
from symfold.fem.mesh import origami_mesh


def _colour(kind: str) -> str:
    return plotting.COLOURS.get(kind, plotting.COLOURS["generator"])


def _triangles(elements: np.ndarray) -> np.ndarray:
    corners = np.asarray(elements)[:, :4] - 1
    return np.vstack([corners[:, [0, 1, 2]], corners[:, [0, 2, 3]]])


def _blend_handles():
    """The colours where the two half-transparent strips coincide, for the legend: which one lies on top is
    matplotlib's drawing order (it varies from panel to panel), so both blends are shown."""
    from matplotlib.colors import to_rgb
    from matplotlib.patches import Patch

    a, b = np.array(to_rgb(plotting.COLOURS["left"])), np.array(to_rgb(plotting.COLOURS["right"]))

    def over(top, bottom):
        return ALPHA * top + (1 - ALPHA) * (ALPHA * bottom + (1 - ALPHA) * np.ones(3))

    return [Patch(facecolor=over(b, a), edgecolor="none", label="coincident strips, B drawn over A"),
            Patch(facecolor=over(a, b), edgecolor="none", label="A drawn over B")]


ALPHA = 0.55  # the strips' opacity: where they coincide both show, blended


def plot_modes(result, path, count: int = 4, scale: float = 0.15):
    """The lowest ``count`` modes: both strips displaced by ``scale`` R at the largest displacement."""
    grid = origami_mesh(result.radius, result.arc_angle_deg, result.width, *result.mesh, result.elements)
    n = grid.strip_nodes
    tri_a = _triangles(grid.elements_a)
    shown = list(zip(result.modes, result.shapes))[:count]
    with plotting.figure(path, 3.6 * max(len(shown), 1) + 0.4, 4.9, layout=None) as fig:
        # a fixed layout with room between the panels: each 3D panel's z label lies right of its box, where a
        # constrained layout put the next panel (which hid it)
        fig.subplots_adjust(left=0.01, right=0.96, wspace=0.18, top=0.8, bottom=0.1)
        for k, (mode, (xyz, u_a, u_b)) in enumerate(shown):
            ax = fig.add_subplot(1, len(shown), k + 1, projection="3d")
            points = []
            for u, colour, offset in ((u_a, plotting.COLOURS["left"], 0), (u_b, plotting.COLOURS["right"], n)):
                p = xyz[offset:offset + n] + scale * result.radius * u
                points.append(p)
                ax.plot_trisurf(p[:, 0], p[:, 1], p[:, 2], triangles=tri_a, color=colour, alpha=ALPHA, linewidth=0)
            plotting.equal_axes_3d(ax, plotting.cube_limits(np.concatenate(points)), unit="R")
            reduced = "" if mode.reduced_load_coefficient is None else f"\nreduced {mode.reduced_load_coefficient:.4f}"
            ax.set_title(f"mode {mode.index}: {mode.kind}\nc = {mode.load_coefficient:.4f}{reduced}")
        fig.legend(handles=plotting.flank_handles("strip A", "strip B", crease=False) + _blend_handles(),
                   loc="lower center", ncol=4, frameon=False)
        fig.suptitle(f"shell buckling modes, ω κg = {result.width / result.radius:.4g}, θ = {result.arc_angle_deg:g}°, "
                     f"displacements × {scale:g} R")
    return path


def plot_width_sweep(sweep, path):
    """c against ω κg with the fits to ω → 0 and the reduced model's c at ω = 0."""
    with plotting.figure(path, 7.0, 4.8) as fig:
        ax = fig.add_subplot(1, 1, 1)
        w = np.asarray(sweep.widths)
        fine = np.linspace(0.0, w.max(), 200)
        for kind, values in sweep.load_coefficients.items():
            colour = _colour(kind)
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
        for kind, extrapolation in sweep.extrapolation.items():
            if extrapolation.get("value") is not None and extrapolation.get("error_estimate") is not None:
                ax.errorbar([0.0], [extrapolation["value"]], yerr=[extrapolation["error_estimate"]], fmt="none",
                            ecolor=_colour(kind), capsize=4, lw=1.2)
        ax.set_xlim(left=-0.01)
        plotting.legend_off_data(ax, fontsize=8)
        ax.set_title(f"width study, θ = {sweep.arc_angle_deg:g}°, h/ω = {sweep.thickness_ratio:.3g}, "
                     f"ν = {sweep.poisson:g}")
    return path


def plot_paths(results, path):
    """Load–shortening curves of the shell runs and of `symfold path` (Fig. 5a analog)."""
    with plotting.figure(path, 7.0, 4.8) as fig:
        ax = fig.add_subplot(1, 1, 1)
        for r in results:
            colour = _colour(r.mode)
            label = f"{r.mode}: shells, ω κg = {r.width / r.radius:.3g}"
            ax.plot(r.shortening, r.load_coefficient, "-", color=colour, label=label,
                    alpha=1.0 if r.width / r.radius < 0.1 else 0.6)
            if r.reduced:
                ax.plot(r.reduced["shortening"], r.reduced["load_coefficient"], "--", color=colour, lw=1,
                        label=f"{r.mode}: symfold path (ω → 0)")
        # the special points at δy = 0: each run's linear buckling load (the same shells) and symfold's
        # critical load of the reduced model, as on load_shortening.png
        linear = [r.linear_buckling_load_coefficient for r in results]
        ax.plot([0.0] * len(linear), linear, marker="s", mfc="none", color="#333333", ms=8, ls="none",
                label="linear buckling load of the shells (fem buckle)")
        critical = [r.reduced["critical_load_coefficient"] for r in results if r.reduced]
        if critical:
            ax.plot([0.0] * len(critical), critical, marker="^", color=plotting.COLOURS["symfold"], ms=9, ls="none",
                    label="critical load, symfold buckle (ω → 0)")
        ax.set_xlabel("end shortening δy κg")
        ax.set_ylabel("c = P / (π D ω κg²)")
        bottom = 0.85 * min(linear + critical)
        ax.set_ylim(bottom=bottom, top=1.05 * max(float(np.max(r.load_coefficient)) for r in results))
        ax.set_title(f"load against end shortening\n(the shells' rise from c = 0 before buckling runs below "
                     f"c = {bottom:.2f}, off the axis)", fontsize=10)
        handles, labels = ax.get_legend_handles_labels()
        unique = dict(zip(labels, handles))
        plotting.legend_off_data(ax, handles=list(unique.values()), labels=list(unique.keys()), fontsize=8)
    return path
