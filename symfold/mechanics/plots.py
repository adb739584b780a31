"""Figures of the buckling and path results (PNG, in the style of ``symfold.plotting``).

``plot_shapes``: the crease at buckling (Fig. 5b analogue); ``plot_load_vs_arc_angle``: c against the arc
angle with the paper's values at 180° and the circular closed form; ``plot_paths``: load against
shortening, loading and unloading, with the critical loads (Fig. 5a analogue).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from symfold import plotting

MODE_LABELS = {"overlaid": "overlaid (mode 1)", "symmetric": "symmetric (mode 2)", "circular": "circular crease"}


def plot_shapes(results, path: Path):
    """κn(s)/max|κn| and τ(s)/max|κn| of each buckled crease (the paper's Fig. 5b analogue)."""
    angle = results[0].arc_angle_deg
    with plotting.figure(path, 9.0, 3.7) as fig:
        axes = fig.subplots(1, 2, sharex=True)
        for r in results:
            scale = float(max(abs(r.normal_curvature).max(), 1e-300))
            s = r.s / r.curve["length"]  # the curve's length L (θ/κg for the arcs)
            colour = plotting.mode_colour(r.mode)
            label = f"{MODE_LABELS.get(r.mode, r.mode)}, c = {r.load_coefficient:.4f}"
            axes[0].plot(s, r.normal_curvature / scale, color=colour, label=label)
            axes[1].plot(s, r.torsion / scale, color=colour, label=label)
        axes[0].set_ylabel(r"normal curvature $\kappa_n\,/\,\max|\kappa_n|$")
        axes[1].set_ylabel(r"torsion $\tau\,/\,\max|\kappa_n|$")
        axes[0].set_title("(a) normal curvature of the crease")
        axes[1].set_title("(b) torsion of the crease")
        for ax in axes:
            ax.set_xlabel("arclength s / L")
            ax.set_xlim(0, 1)
            ax.axhline(0, color="0.6", lw=0.6)
        plotting.legend_off_data(axes[1])
        where = f"arc angle {angle:g}°" if results[0].curve["is_arc"] else f"turning {angle:.4g}°"
        fig.suptitle(f"crease at buckling (eigenmodes, {where}, amplitude normalised)")


def plot_load_vs_arc_angle(angles, coefficients: dict, path: Path, paper: dict | None = None):
    """c = P/(π D ω κg²) against the arc angle θ for each mode (log scale, plain ticks).

    ``coefficients`` maps a mode to its c at ``angles``; ``paper`` maps a mode to the paper's printed c at
    θ = 180° (eq:eP1, eq:eP2, the remark after eq:eP2), marked as open diamonds; the circular crease's
    closed form (derived, ``generated.small_deformation.circular_load_coefficient``) is drawn as a line.
    """
    from symfold.generated import small_deformation as generated_small_deformation

    closed_form = generated_small_deformation.circular_load_coefficient()
    theta = np.linspace(min(angles), max(angles), 200)
    circular = np.array([float(closed_form(math.radians(t))) for t in theta])
    with plotting.figure(path, 6.8, 4.6) as fig:
        ax = fig.subplots()
        ax.plot(theta, circular, color=plotting.mode_colour("circular"), lw=1.0, ls="--",
                label="circular crease, closed form")
        for mode, values in coefficients.items():
            marker = "s" if mode == "circular" else "o"
            ax.plot(angles, values, marker=marker, ms=5, color=plotting.mode_colour(mode),
                    lw=1.4 if mode != "circular" else 0, label=f"symfold: {MODE_LABELS.get(mode, mode)}")
        for k, value in enumerate((paper or {}).values()):
            ax.plot([180.0], [value], **plotting.paper_marker(label="paper, θ = 180° (eq:eP1, eq:eP2)"
                                                              if k == 0 else None))
        if paper and 180 in list(angles):  # zoom on θ = 180°: symfold beside the paper's printed values
            inset = ax.inset_axes((0.065, 0.055, 0.26, 0.25))  # the empty lower left, below the curves
            k = list(angles).index(180)
            for x, (mode, values) in enumerate(coefficients.items()):
                # symfold's value (filled, left) and the paper's (open diamond, right) side by side
                inset.plot([x - 0.17], [values[k]], marker="s" if mode == "circular" else "o", ms=6, ls="none",
                           color=plotting.mode_colour(mode))
                if mode in paper:
                    inset.plot([x + 0.17], [paper[mode]], **plotting.paper_marker(ms=6))
                    inset.annotate(f"{values[k]:.4f}\n{paper[mode]:g}", (x, min(values[k], paper[mode])),
                                   xytext=(0, -7), textcoords="offset points", ha="center", va="top", fontsize=7)
            inset.set_xticks(range(len(coefficients)), [m[:4] + "." for m in coefficients], fontsize=7)
            inset.set_xlim(-0.6, len(coefficients) - 0.4)
            inset.set_ylim(0.66, 1.05)
            inset.tick_params(labelsize=7)
            inset.set_title("θ = 180°: symfold (filled) / paper (◇)", fontsize=7.5)
        ax.set_yscale("log")
        low, high = min(min(v) for v in coefficients.values()), max(max(v) for v in coefficients.values())
        plotting.plain_log_axis(ax.yaxis, [t for t in (0.3, 0.4, 0.5, 0.6, 0.8, 1, 1.5, 2, 3, 4, 6, 8, 10)
                                           if 0.9 * low <= t <= 1.1 * high])
        ax.set_xticks(angles)
        ax.set_xlabel("arc angle θ of the reference arcs [°]")
        ax.set_ylabel(r"load coefficient $c = P\,/\,(\pi D\omega\kappa_g^2)$")
        ax.set_title("critical load of the degenerate origami against its arc angle")
        plotting.legend_off_data(ax, fontsize=8)



def plot_ellipse_family(ratios, coefficients: dict, path: Path):
    """c = P/(π D ω κ̄g²) of half ellipses against their aspect ratio b/a, with the error bounds as bars.

    ``coefficients`` maps a mode to its (c, bound) pairs at ``ratios``; κ̄g = π/L, the mean geodesic
    curvature (b/a = 1 is the paper's semicircle)."""
    with plotting.figure(path, 6.8, 4.6) as fig:
        ax = fig.subplots()
        for mode, values in coefficients.items():
            ax.errorbar(ratios, [c for c, _ in values], yerr=[e for _, e in values], marker="o", ms=5, capsize=3,
                        color=plotting.mode_colour(mode), label=f"symfold: {MODE_LABELS.get(mode, mode)}")
        ax.axvline(1.0, color="0.6", lw=0.6, ls=":", label="b/a = 1: the semicircle (the paper's case)")
        ax.set_xlabel("aspect ratio b/a of the half ellipse x = a cos φ, y = b sin φ (chord 2a)")
        ax.set_ylabel(r"load coefficient $c = P\,/\,(\pi D\omega\bar\kappa_g^2)$, $\bar\kappa_g = \pi/L$")
        ax.set_title("critical load of two strips cut along a half ellipse")
        plotting.legend_off_data(ax, fontsize=8)

def plot_paths(paths, filename, critical_loads: dict | None = None, paper: dict | None = None):
    """Load coefficient against end shortening for each mode, loading and unloading (Fig. 5a analogue).

    ``critical_loads``: symfold's critical c per mode (red triangles, as the paper's predicted loads);
    ``paper``: the paper's printed c per mode (open diamonds at δy = 0).
    """
    with plotting.figure(filename, 7.0, 4.8) as fig:
        ax = fig.subplots()
        for path in paths:
            colour = plotting.mode_colour(path.mode)
            d, c, stable = path.shortening, path.load_coefficient, path.stable
            name = MODE_LABELS.get(path.mode, path.mode)
            ax.plot(d, np.where(stable, c, np.nan), "-", color=colour, label=f"{name}: loading, stable")
            if not np.all(stable):
                ax.plot(d, np.where(stable, np.nan, c), ":", color=colour, label=f"{name}: loading, unstable")
            if path.unloading:
                du = np.array([p.shortening for p in path.unloading])
                cu = np.array([p.load_coefficient for p in path.unloading])
                ax.plot(du, cu, "o", color=colour, ms=4, mfc="white", mew=1.1, markevery=max(1, len(du) // 12),
                        label=f"{name}: unloading")
            away = path.first_inadmissible_step_away_from_ends
            if away is not None:
                ax.axvline(path.points[away].shortening, color=colour, lw=0.8, ls="-.",
                           label=f"{name}: generators cross inside a strip")
            for special in path.limit_points + tuple(b for b in path.bifurcations
                                                     if b["kind"] != "bifurcation_from_trivial_branch"):
                ax.plot(special["parameter"], special["load"], "kx", ms=7)
        modes = [p.mode for p in paths]
        marks = {m: v for m, v in (critical_loads or {}).items() if m in modes and v is not None}
        if marks:
            ax.plot([0.0] * len(marks), list(marks.values()), marker="^", color=plotting.COLOURS["symfold"], ms=9,
                    ls="none", label="critical load, symfold buckle")
        quoted = {m: v for m, v in (paper or {}).items() if m in modes}
        if quoted:
            ax.plot([0.0] * len(quoted), list(quoted.values()), **plotting.paper_marker(
                ms=9, label="critical load printed in the paper"))
        unit = paths[0].curve["length_unit"] if paths else "1/κg"
        ax.set_xlabel(r"end shortening $\delta y$ [$1/\kappa_g$]" if unit == "1/κg" else f"end shortening δy [{unit}]")
        ax.set_ylabel(r"load coefficient $c = P\,/\,(\pi D\omega\kappa_g^2)$")
        span = max(float(np.max(p.shortening)) for p in paths)
        ax.set_xlim(-0.03 * span, 1.03 * span)
        ax.set_title(f"load–shortening paths beyond buckling (arc angle {paths[0].arc_angle_deg:g}°)")
        plotting.legend_off_data(ax, fontsize=8)
