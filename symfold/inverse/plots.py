"""Figures of a design: the outer iterations' convergence, and the designed curve's geodesic curvature."""
from __future__ import annotations

import sys

import numpy as np

from symfold import plotting
from symfold.geometry.spec import parse_spec
from symfold.inverse.family import bernstein

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10
    import tomli as tomllib


def plot_history(result, path):
    """c of the goal's mode and the objective against the outer iteration."""
    history = result.history
    with plotting.figure(path, 8.0, 3.4) as fig:
        axes = fig.subplots(1, 2)
        k = [h["iteration"] for h in history]
        axes[0].plot(k, [h["value"] for h in history], "o-", color=plotting.mode_colour(result.mode))
        if result.target is not None:
            axes[0].axhline(result.target, color="0.5", lw=0.8, ls="--", label=f"target {result.target:g}")
            axes[0].legend(loc="best")
            misfit = [max(abs(h["value"] - result.target), 1e-17) for h in history]
            axes[1].semilogy(k, misfit, "o-", color="0.2")
            axes[1].set_ylabel("|c − target|")
        else:
            axes[1].plot(k, [h["objective"] for h in history], "o-", color="0.2")
            axes[1].set_ylabel("objective")
        axes[0].set_ylabel(f"{result.mode} load coefficient c")
        for ax in axes:
            ax.set_xlabel("outer iteration (all rounds; 0 the start)")
            ax.xaxis.get_major_locator().set_params(integer=True)
        fig.suptitle(f"design convergence: {result.outer_iterations} iterations, {result.inner_solves} inner solves")


def plot_curvature(result, path):
    """κg(s) of the design, and its start, on [0, L]."""
    n = len(result.coefficients) - 1
    u = np.linspace(0.0, 1.0, 201)
    values, _ = bernstein(n, u)
    with plotting.figure(path, 6.0, 3.6) as fig:
        ax = fig.subplots()
        start = np.asarray(result.history[0]["coefficients"]) if result.history else None
        if start is not None:
            ax.plot(u * result.length, values @ start, color="0.6", ls="--", label="start")
        ax.plot(u * result.length, values @ np.asarray(result.coefficients), color=plotting.mode_colour(result.mode),
                label=f"design: {result.mode} c = {result.achieved:.6f}")
        ax.set_xlabel(f"arclength s ({result.length_unit})")
        ax.set_ylabel(f"geodesic curvature κg (1/{result.length_unit})")
        ax.set_ylim(bottom=0)
        ax.legend(loc="best")
        ax.set_title(f"designed crease curve, turning {result.turning_deg:.4g}°")


def plot_shape(result, path):
    """The designed crease (as ``symfold fold`` builds it from the written spec) through the target points, and
    its κ(s), τ(s) with the interfaces' κg."""
    crease = parse_spec(tomllib.loads(result.spec_toml)).crease()
    points = np.asarray(result.goal["points"])
    unit, u = result.length_unit, np.linspace(0.0, 1.0, 201)
    with plotting.figure(path, 9.0, 4.0) as fig:
        ax = fig.add_subplot(1, 2, 1, projection="3d")
        ax.plot(*crease.position.T, color="0.2", label="designed crease")
        ax.scatter(*points.T, color="C3", s=18, label="target points")
        ax.set_xlabel(f"x ({unit})")
        ax.set_ylabel(f"y ({unit})")
        ax.set_zlabel(f"z ({unit})")
        ax.legend(loc="best")
        ax.set_title(f"RMS distance {result.residual_rms:.2g} {unit}")
        ax = fig.add_subplot(1, 2, 2)
        for name, coefficients, colour in (("curvature κ", result.curvature_coefficients, "C0"),
                                           ("torsion τ", result.torsion_coefficients, "C1")):
            values, _ = bernstein(len(coefficients) - 1, u)
            ax.plot(u * result.length, values @ np.asarray(coefficients), color=colour, label=name)
        for side, value, style in (("left", result.left_curvature, "--"), ("right", result.right_curvature, ":")):
            ax.axhline(value, color="0.5", ls=style, lw=0.9, label=f"{side} interface κg")
        ax.set_xlabel(f"arclength s ({unit})")
        ax.set_ylabel(f"1/{unit}")
        ax.legend(loc="best", fontsize="small")
        ax.set_title("the design's κ, τ and κg")
