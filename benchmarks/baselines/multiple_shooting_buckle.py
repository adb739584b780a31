"""Baseline for benchmarks/bench_startup.py: a plain CasADi multiple-shooting script for the overlaid buckling load.

What a user might write in an afternoon: the same model as ``symfold buckle --mode overlaid`` (the
crease's Sadowsky energy minimised at a small end shortening; the generated kinematics and energy
density of symfold), transcribed by multiple shooting with one RK4 step per interval and controls
constant on each interval, solved once by IPOPT; c ≈ E/(π δy) at one small shortening (first-order
biased in δy, first-order in the mesh for the energy). Prints one JSON line.

    python benchmarks/baselines/multiple_shooting_buckle.py [--intervals 200]
"""
from __future__ import annotations

import argparse
import json
import math
import time

import casadi as ca

from symfold.generated import degenerate_crease as kinematics
from symfold.generated import mechanics as generated


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--intervals", type=int, default=200)
    parser.add_argument("--shortening", type=float, default=1e-3)
    args = parser.parse_args()
    start = time.perf_counter()
    N, theta, dy = args.intervals, math.pi, args.shortening
    h = theta / N
    x = ca.SX.sym("x", 13)  # r, t, n, b, κn
    u = ca.SX.sym("u", 2)  # κn', t = cot β
    kappa, _, tau = kinematics.crease_curvature_torsion()(1.0, 0.0, x[12], u[0], u[1])  # κg = 1, κg' = 0
    xdot = ca.vertcat(generated.crease_frenet_rhs()(x[:12], kappa, tau), u[0])
    f = ca.Function("f", [x, u], [xdot, generated.crease_energy_density()(x[12], u[1], 1.0, 1.0)])
    k1, e1 = f(x, u)
    k2, e2 = f(x + h / 2 * k1, u)
    k3, e3 = f(x + h / 2 * k2, u)
    k4, e4 = f(x + h * k3, u)
    step = ca.Function("step", [x, u], [x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), h / 6 * (e1 + 2 * e2 + 2 * e3 + e4)])
    X = ca.SX.sym("X", 13, N + 1)
    U = ca.SX.sym("U", 2, N)
    ends, energies = step.map(N)(X[:, :N], U)
    g = ca.vertcat(ca.vec(ends - X[:, 1:]), ca.norm_2(X[:3, N]) - (2.0 - dy))
    w = ca.vertcat(ca.vec(X), ca.vec(U))
    start_state = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]
    lbw = [-ca.inf] * w.shape[0]
    ubw = [ca.inf] * w.shape[0]
    lbw[:12] = ubw[:12] = start_state
    w0 = []
    amplitude = 0.5 * math.sqrt(dy)
    for k in range(N + 1):
        s = k * h
        w0 += [math.sin(s), 1 - math.cos(s), 0, math.cos(s), math.sin(s), 0, -math.sin(s), math.cos(s), 0, 0, 0, 1,
               amplitude * math.sin(s)]
    w0 += [amplitude * math.cos(k * h + h / 2) if j == 0 else 0.0 for k in range(N) for j in range(2)]
    solver = ca.nlpsol("solver", "ipopt", {"x": w, "f": ca.sum2(energies), "g": g},
                       {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes"})
    result = solver(x0=w0, lbx=lbw, ubx=ubw, lbg=0, ubg=0)
    c = float(result["f"]) / (math.pi * dy)
    print(json.dumps({"load_coefficient": c, "status": solver.stats()["return_status"], "intervals": N,
                      "seconds_in_process": time.perf_counter() - start}))


if __name__ == "__main__":
    main()
