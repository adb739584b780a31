"""The finite-width buckling load beside the shell model's width sweep (docs/buckling.md, "Against the shell").

``width_comparison`` solves ``critical_load(mode, width=W)`` at the widths of the stored shell sweep
(``benchmarks/results/fem_width_sweep.json``, from ``symfold fem buckle --width-sweep``) and the narrow limit;
``plot_width_comparison`` draws the shell points with their error bars, the Sadowsky constants and the
finite-width curves.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from symfold import plotting
from symfold.mechanics import buckling
from symfold.numerics.strategy import SolverOptions
from symfold.results import Result

#: the stored shell sweep (a run of ``symfold fem buckle --width-sweep``; ccx is not needed to compare with it)
SHELL_SWEEP = Path(__file__).resolve().parents[2] / "benchmarks" / "results" / "fem_width_sweep.json"
MODES = ("overlaid", "symmetric")


def shell_sweep(path: Path = SHELL_SWEEP) -> dict:
    """The stored shell width sweep: widths ω κg, c per mode, error bars, the ω → 0 extrapolation."""
    return json.loads(Path(path).read_text())


@dataclass(frozen=True)
class WidthComparison(Result):
    """c of the finite-width model (and its bound) at the shell's widths, beside the shell's c (ω κg units)."""

    widths: tuple
    load_coefficient: dict  # {mode: [c at each width]}
    load_coefficient_error: dict
    narrow: dict  # {mode: c at W = 0}
    shell: dict  # the stored sweep
    relative_difference: dict  # {mode: [c_model/c_shell − 1]}


def width_comparison(modes=MODES, tol=None, progress=None) -> WidthComparison:
    """Solve the finite-width model at every width of the stored shell sweep (semicircle, ν = 0)."""
    shell = shell_sweep()
    widths = tuple(float(w) for w in shell["widths"])
    loads, errors, narrow, differences = {}, {}, {}, {}
    for mode in modes:
        narrow[mode] = float(buckling.critical_load(mode, solver=SolverOptions(tol=tol)).load_coefficient)
        results = []
        for width in widths:
            results.append(buckling.critical_load(mode, width=width, solver=SolverOptions(tol=tol)))
            if progress is not None:
                progress(1)
        loads[mode] = [float(r.load_coefficient) for r in results]
        errors[mode] = [float(r.load_coefficient_error) for r in results]
        differences[mode] = [c / s - 1.0 for c, s in zip(loads[mode], shell["load_coefficient"][mode])]
    return WidthComparison(widths=widths, load_coefficient=loads, load_coefficient_error=errors, narrow=narrow,
                           shell=shell, relative_difference=differences)


def plot_width_comparison(study: WidthComparison, path: Path):
    """c against ω κg: shell points with error bars, the Sadowsky constant (W = 0) and the finite-width model."""
    with plotting.figure(path, 6.4, 4.2) as fig:
        ax = fig.subplots(1, 1)
        for mode in study.load_coefficient:
            colour = plotting.mode_colour(mode)
            widths = np.asarray(study.widths)
            ax.errorbar(widths, study.shell["load_coefficient"][mode], yerr=study.shell["error"][mode], fmt="o",
                        color=colour, mfc="none", capsize=3, label=f"{mode}: shell (CalculiX S8R)")
            ax.plot(np.concatenate([[0.0], widths]), [study.narrow[mode]] + study.load_coefficient[mode], "-",
                    color=colour, label=f"{mode}: finite-width flanks (symfold buckle --width)")
            ax.axhline(study.narrow[mode], color=colour, ls=":", lw=1.0, label=f"{mode}: Sadowsky (narrow limit)")
        ax.set_xlabel(r"strip width $\omega\,\kappa_g$")
        ax.set_ylabel(r"load coefficient $c = P/(\pi D \omega \kappa_g^2)$")
        ax.set_xlim(0, 1.05 * max(study.widths))
        ax.set_title("Buckling load against strip width (semicircle, ν = 0)")
        ax.legend(loc="upper left", fontsize=7)
