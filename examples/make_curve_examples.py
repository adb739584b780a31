"""Regenerate the CSV files of the buckling curve examples (run from this folder: python make_curve_examples.py).

curve_semicircle_points.csv: 161 points of a semicircle of radius 50 mm (the paper's two-arc origami);
curve_half_ellipse_points.csv: 161 points of the half ellipse x = 60 cos φ, y = 40 sin φ, φ ∈ [0, π].
Both run counter-clockwise (κg > 0); the points are equally spaced in φ.
"""
import numpy as np

phi = np.linspace(0.0, np.pi, 161)
points = np.c_[50.0 * np.cos(phi), 50.0 * np.sin(phi)]
np.savetxt("curve_semicircle_points.csv", points, delimiter=",", fmt="%.15g", header="x,y", comments="")
phi = np.linspace(0.0, np.pi, 161)
points = np.c_[60.0 * np.cos(phi), 40.0 * np.sin(phi)]
np.savetxt("curve_half_ellipse_points.csv", points, delimiter=",", fmt="%.15g", header="x,y", comments="")
