"""Regenerate the CSV files of sampled_crease.toml (run from this folder: python make_sampled_example.py).

The crease has curvature κ(s) = 0.025 (1 + 0.3 sin(2πs/L)) and torsion τ(s) = 0.004 + 0.003 cos(2πs/L),
integrated by the Frenet–Serret equations; the left interface is the planar curve of geodesic
curvature κg(s) = κ(s)/2 − 0.005 (so κ > |κg| everywhere). Both are sampled at 41 points.
"""
import numpy as np
from scipy.integrate import cumulative_simpson

from symfold.geometry.frenet import integrate_frenet

L = 120.0
s = np.linspace(0.0, L, 2001)
kappa = lambda x: 0.025 * (1 + 0.3 * np.sin(2 * np.pi * x / L))  # noqa: E731
tau = lambda x: 0.004 + 0.003 * np.cos(2 * np.pi * x / L)  # noqa: E731
crease = integrate_frenet(s, kappa, tau)
heading = cumulative_simpson(kappa(s) / 2 - 0.005, x=s, initial=0.0)
x = cumulative_simpson(np.cos(heading), x=s, initial=0.0)
y = cumulative_simpson(np.sin(heading), x=s, initial=0.0)
pick = np.linspace(0, s.size - 1, 41).astype(int)
np.savetxt("sampled_crease_points.csv", crease.position[pick], delimiter=",", fmt="%.12g", header="x,y,z", comments="")
np.savetxt("sampled_left_interface.csv", np.c_[x, y][pick], delimiter=",", fmt="%.12g", header="x,y", comments="")
