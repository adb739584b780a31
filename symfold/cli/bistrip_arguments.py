"""The options and help text of ``symfold bistrip`` (its command module, ``cli/commands/bistrip.py``, runs them)."""
from __future__ import annotations

from symfold.cli.options import output_path

DESCRIPTION = """\
Solve the bistrip boundary-value problem (eq:bvp) for the crease of a curved-crease origami modelled
as two anisotropic Kirchhoff rods (the strips) sharing the crease, in the regular state (theta, theta', tau,
M1, M2, N1, N2, N3) (the signed fold angle, the global moment; derived symbolically from Appendix B), so a
strip's normal curvature may change sign and the crease may pass the flat state; m12, m22 are reported
(null where they blow up, at a flat crossing with M1 != 0). Direct collocation (Gauss-Legendre, degree 5 by
default), solved by IPOPT; --method newton solves the same square system by damped Newton, auto tries
IPOPT, then Newton.

End conditions (--ends):
  paper    the paper's (eq:bvp): kappa_a = kappa_b, kappa'_a = -kappa'_b, tau_a = +-tau_b (--torsion-ends),
           M1 = M2 = 0 at the start and the force N0 = --force N1,N2,N3 at the start in the crease frame (n, b, t).
           They leave a twisting couple at s = 0 and a couple at s = L (printed).
  pinned   ball joints at both ends: zero resultant moment at both ends, free fold angle, the force along the
           chord; --load P (compression > 0, tension < 0) or --shortening D (end shortening against the
           unloaded chord; passes limit points of the load).
  clamped  both ends held in the unloaded state's frames, the far end sliding along the unloaded chord;
           --load P or --shortening D.
  natural  the paper's ends with theta' = 0 (kappa' = 0) at both ends in place of kappa_a = kappa_b,
           kappa'_a = -kappa'_b: no family of unloaded equilibria, so --path leaves zero load regularly
           (docs/bistrip.md, "The unloaded family and natural ends"). With --path only.
Every result reports force_fixed (N in the fixed frame: the crease frame at s = 0) and end_moments (M at
s = 0 and s = L in the fixed frame).

Accuracy: every result meets --tol (default 1e-6 on kappa(s), tau(s), max-norm) unless it says otherwise.
The mesh is doubled from 8 intervals graded 0.5 until the field_error bound (2 |u_N - u_2N|, from a Newton
solve on twice the intervals) meets it; --intervals N alone fixes the mesh and reports whether its bound meets
the tolerance; a preset keeps its documented mesh (all six meet 1e-6). A tolerance not met is printed and
given in the JSON (report.accuracy.met false, with the reason). The summary prints each value to the
digits its own refinement bound supports. Paths check every point and, without --intervals, retrace on
doubled meshes until every point meets the tolerance (path.accuracy: the worst field_error).

When the direct solve from the default guess fails, the load is reached by continuation from zero load
(pseudo-arclength in the load factor, --continuation auto). Which equilibrium is returned when several
exist: the direct solve's (Newton/IPOPT from the unloaded uniform shape); failing that, the first one met
at the load on the branch that leaves the unloaded state (for the paper's ends: where the bifurcation
equation holds on the family of unloaded equilibria nearest the uniform state); the branch points met are
listed under solver.legs. A load that cannot be reached exits 2 naming the load fraction reached and why
(a limit point of the load, the fold closing at station s, the rigid model's moment singularity at a flat
crossing with M1 != 0 (try --in-plane-stiffness), a mesh that does not converge, the solver status).

Examples:
  symfold bistrip --mode 3 --plot mode3.png --json
  symfold bistrip --force 0.1,0.01,0 --torsion-ends same --length 15 --geodesic-curvatures 0.3,-0.3
  symfold bistrip --ends pinned --load 0.5 --json
  symfold bistrip --ends pinned --shortening 4 --path --steps 80 --plot path.png --json

--path traces the force-displacement path lambda * load for lambda from 0 to --max-load-factor in about
--steps steps: JSON points with load_factor, applied_force, load, end_displacement (the work-conjugate of the
load), end_to_end, energy, stable, morse_index and the crease fields; limit points and bifurcations are
listed (--switch-branch follows the branch at the first bifurcation; --unload traces back to zero). For
pinned and clamped ends stability is the Morse index of the second variation of the potential (rods'
bending and twisting, crease spring, minus the load's work) on the constraint tangent space; the paper's
end conditions derive from no potential, so stable is null for them. Every point is tested for contact:
admissible is false where a strip passes through the other or through itself (then stable is null: such a
state is not physical), gap is the strips' smallest distance (negative: the penetration depth), and
first_contact gives the load, displacement, gap and crease stations where the strips first touch, located
by bisection on the path between the last admissible and the first inadmissible point. --plot writes force
against displacement (stable solid, unstable dashed, special points marked, the stretch past the first
contact grey dashed from a cross).

--all-branches lists every distinct equilibrium found at the load by deflated Newton on the collocation
system (from the initial guess, the states of the continuation from zero load and smooth shapes around the
unloaded state, each solution deflated before the next solve): energy, end moments, curvature and torsion
ranges, field-error bound and, for pinned and clamped ends, stability. The default solution (the one
`symfold bistrip` returns without the option) is listed first and marked; mesh artefacts (solutions that do
not persist on twice the intervals) are counted, not listed.

--in-plane-stiffness EI_G also solves the model in which each strip's geodesic curvature kappa cos(alpha_i) is
a field with bending energy EI_g/2 (kappa cos alpha_i - kappa_gi)^2 instead of the rigid constraint (state
kappa, alpha1, alpha2, the strips' twists, N), from the rigid solution; report.in_plane holds its fields, the
in-plane moments EI_g (kappa cos alpha_i - kappa_gi) (the rigid m12, m22) and its distance to the rigid
solution, which falls as 1/EI_g.

--mode N uses the documented preset of Fig. 6's mode N (force, end condition, parameters, initial
guess); any option given explicitly overrides the preset. The crease is rebuilt from kappa, tau by the
Frenet-Serret equations, the two strips are narrow developable surfaces (generator length
--strip-width) and their mutual intersection is tested (surfaces_intersect). --check-scipy also
solves the same equations with scipy's solve_bvp (paper ends; started from the collocation solution) and
reports the difference.
"""


def add_arguments(parser):
    parser.add_argument("--mode", type=int, default=None, choices=range(1, 7), metavar="N",
                        help="the preset of Fig. 6's mode N, 1 to 6")
    parser.add_argument("--force", default=None,
                        help="applied force N0 = N1,N2,N3 in the crease frame (n, b, t); |N0| at most 1e6 "
                             "min(EI)/L^2")
    parser.add_argument("--torsion-ends", default=None, choices=("same", "opposite"),
                        help="tau_a = tau_b (same) or tau_a = -tau_b (opposite)")
    parser.add_argument("--length", type=float, default=None, help="crease length")
    parser.add_argument("--geodesic-curvatures", default=None, help="kg1,kg2 of the two strips (constant)")
    parser.add_argument("--stiffness", default=None,
                        help="EI,GJ (both strips) or EI1,EI2,GJ1,GJ2 (default 1,1)")
    parser.add_argument("--crease-stiffness", type=float, default=None, help="K of the crease's rotational spring")
    parser.add_argument("--rest-angle", type=float, default=None, help="theta0: rest value of alpha1 - alpha2 (rad)")
    parser.add_argument("--strip-width", type=float, default=None, help="generator length of the narrow strips")
    parser.add_argument("--intervals", "--nodes", dest="nodes", metavar="N", type=int, default=None,
                        help="collocation intervals, 4 to 640 with intervals x degree at most 3200 (640 x 5, "
                             "355 x 9: one solve about 45 s of one core, 1.3 GB; 320 x 5 took 17 s; --path pays "
                             "it at every step): fixes the mesh (its field_error is still checked against --tol), or "
                             "with --tol the mesh the doubling starts from (default: the preset's, else chosen for "
                             "the tolerance, doubling from 8) "
                             "(--nodes: its old name, deprecated, removed in the next release)")
    parser.add_argument("--degree", type=int, default=None,
                        help="collocation degree (Gauss-Legendre), 1 to 9 (default: the preset's, else 5)")
    parser.add_argument("--tol", type=float, default=None,
                        help="accuracy of kappa(s), tau(s) (max-norm; default 1e-06): the mesh is doubled "
                             "from 8 (or --intervals) intervals until the field_error bound meets it; a "
                             "tolerance not met (a fixed --intervals or preset mesh, the mesh limit, the round-off "
                             "floor of about 1e-13) is reported (accuracy.met false, with the reason)")
    parser.add_argument("--grading", type=float, default=None,
                        help="cluster the mesh points towards both ends, 0 (uniform) to <1 "
                             "(default: the preset's, else 0.5 for a mesh chosen for the tolerance, 0 with "
                             "--intervals)")
    parser.add_argument("--method", "--solver", dest="method", choices=("ipopt", "newton", "auto", "fatrop"),
                        default="ipopt",
                        help="ipopt: the collocation equations as a constrained NLP (default, most robust); newton: "
                             "damped Newton on them (1.1-2.7x faster on the presets); auto: IPOPT, then Newton; "
                             "fatrop: CasADi's stage-structured solver (slower, fails on modes 3, 4, 6; 60 s limit)")
    parser.add_argument("--exact-hessian", action="store_true",
                        help="give IPOPT CasADi's exact Lagrangian Hessian instead of the zero block the "
                             "square zero-objective NLP allows (same iterates, slower; docs/bistrip.md)")
    parser.add_argument("--guess-curvature", type=float, default=None, help="initial guess: mean curvature")
    parser.add_argument("--guess-torsion", type=float, default=None, help="initial guess: mean torsion")
    parser.add_argument("--guess-torsion-amplitude", type=float, default=None,
                        help="initial guess: amplitude of tau1 cos(pi s/L)")
    parser.add_argument("--ends", choices=("paper", "pinned", "clamped", "natural"), default=None,
                        help="end conditions: the paper's (default), pinned (ball joints), clamped, or natural "
                             "(the paper's with theta' = 0 at both ends; --path only) (see above)")
    parser.add_argument("--load", type=float, default=None,
                        help="pinned/clamped: axial force P along the chord or axis (compression > 0); |P| at most "
                             "1e6 min(EI)/L^2")
    parser.add_argument("--shortening", type=float, default=None,
                        help="pinned/clamped: end shortening D against the unloaded chord (displacement control)")
    parser.add_argument("--continuation", choices=("auto", "never", "always"), default="auto",
                        help="continue from zero load when the direct solve fails (auto), never, or always")
    parser.add_argument("--path", action="store_true", help="trace the force-displacement path from zero load")
    parser.add_argument("--steps", type=int, default=None,
                        help="--path: about this many steps, 1 to 1000 (default 50; about 0.1 s of one core a step "
                             "on the default pinned mesh: 80 steps took 9.3 s, so 1000 about 2 minutes)")
    parser.add_argument("--max-load-factor", type=float, default=None,
                        help="--path: the largest load factor lambda, positive (default 1: the given load)")
    parser.add_argument("--unload", action="store_true", help="--path: also trace back to zero load and compare")
    parser.add_argument("--switch-branch", action="store_true",
                        help="--path: follow the branch that crosses at the first bifurcation")
    parser.add_argument("--contact", action="store_true",
                        help="--path, --ends pinned --shortening D: from the strips' first contact on, continue with "
                             "their non-penetration imposed (IPOPT on the potential energy with gap >= 0 for the "
                             "strips' boundary points and edges near a strip, the closest point's surface "
                             "coordinates as unknowns, and a separating plane between a strip's two end corners; the "
                             "multipliers are the contact forces; see above)")
    parser.add_argument("--in-plane-stiffness", type=float, default=None, metavar="EI_G",
                        help="also solve with a finite in-plane stiffness EI_g of the strips (default: infinite, the "
                             "paper's rigid geodesic curvature); reported under report.in_plane (paper ends)")
    parser.add_argument("--all-branches", action="store_true",
                        help="list every distinct equilibrium found at the load (deflated Newton), the default marked")
    parser.add_argument("--check-scipy", action="store_true", help="also solve with scipy solve_bvp and compare")
    parser.add_argument("--plot", type=output_path, default=None,
                        help="write the crease, strips and fields to this PNG")
    parser.add_argument("--html", type=output_path, default=None,
                        help="write an interactive page here (self-contained; needs plotly): the crease and strips in "
                             "3D beside kappa(s), tau(s); with --path the force against the displacement and the "
                             "crease at the point under the pointer")


#: library fields whose option has another name (errors name the option)
OPTION_FIELDS = {"nodes": "--intervals", "intervals": "--intervals", "crease_rest_angle": "--rest-angle",
                 "bending_stiffness": "--stiffness", "torsional_stiffness": "--stiffness", "applied_force": "--force",
                 "initial_guess": "--guess-curvature",
                 **{f"initial_guess.{k}": f"--guess-{k.replace('_', '-')}"
                    for k in ("curvature", "torsion", "torsion_amplitude")}}
