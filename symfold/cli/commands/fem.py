"""``symfold fem``: shell finite elements (CalculiX) beside the reduced models (Sec. 3.2, Fig. 5)."""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from symfold.cli.options import arc_angle_option, output_path
from symfold.errors import SpecError

NAME = "fem"
ORDER = 45
HELP = "shell finite elements (CalculiX ccx): buckling modes, width study and load paths beside the reduced models"
DESCRIPTION = """\
Cross-validate the reduced (Sadowsky) models with a shell model of the degenerate origami run by
CalculiX (`ccx`, Debian package calculix-ccx): two coincident annular strips of width W on the
concave side of the crease arc (radius R, so kg = 1/R), joined along the crease as a free hinge,
the crease ends pinned (one fixed, one sliding along the chord) and compressed along the chord.

  symfold fem buckle   linear buckling (*BUCKLE): every mode classified overlaid / symmetric /
                       other, its c = P/(pi D omega kg^2) beside `symfold buckle`; the difference
                       from a half mesh; --convergence (3 meshes), --width-sweep (omega kg from
                       1/3 to 1/48, extrapolated to omega -> 0)
  symfold fem path     geometrically nonlinear, displacement-controlled run (*STATIC, NLGEOM)
                       from a buckling-mode imperfection, beside `symfold path`
  symfold fem plate    the pipeline on a closed form: a simply supported plate in compression

D = E h^3/(12 (1 - nu^2)). Linear buckling lets the sheet bend anticlastically, so at nu > 0 its
loads scale nearer E h^3/12 than D: compare with the reduced model at nu = 0 (the default); see
docs/fem.md. Runs take seconds (buckling) to minutes (paths) on one thread; errors name the option.
"""


def _pair(text):
    try:
        a, b = (int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected two integers NA,NL, got {text!r}") from None
    return a, b


def _geometry(p):
    p.add_argument("--json", action="store_true", default=argparse.SUPPRESS, help="print the result as JSON")
    p.add_argument("--arc-angle", type=float, default=None, help="arc angle of the crease, degrees (default 180)")
    p.add_argument("--curve", type=Path, default=None, help="crease arc from a TOML curve (fold-spec interface "
                   "format, type = \"arc\"; or a fold spec's left.interface) instead of --arc-angle/--radius")
    p.add_argument("--radius", type=float, default=None, help="crease radius R = 1/kg, 1e-6 to 1e6 (default 1)")
    p.add_argument("--width", type=float, default=None,
                   help="one strip's width omega, 0.001 R to below R (default R/3, the paper's)")
    p.add_argument("--thickness", type=float, default=None,
                   help="sheet thickness h, 1e-4 to 1/4 of the width (default width/30)")
    p.add_argument("--poisson", type=float, default=0.0,
                   help="Poisson's ratio nu, strictly between -1 and 0.5 (default 0, see above)")
    p.add_argument("--youngs", type=float, default=1.0, help="Young's modulus E (default 1; c does not depend on it)")
    p.add_argument("--elements", default=None, help="S8R (default) or S4 (locks for thin sheets)")
    p.add_argument("--mesh", type=_pair, default=None, help="NA,NL elements across, along each strip "
                   "(NL even; default 4 and 20 per radian of arc); NA x NL at most 6000 (a buckling run "
                   "about a minute of one core: 16,256 took 39 s and 1.2 GB; a path run pays it per increment)")
    p.add_argument("--no-compare", action="store_true", help="skip the reduced model")
    p.add_argument("--timeout", type=float, default=None, help="seconds allowed per ccx run, 1 to 604800 (default 900)")
    p.add_argument("--threads", type=int, default=None,
                   help="ccx threads, 1 to the usable cores (default 1: more gain under 10 %% alone and run much "
                        "slower beside another process)")
    p.add_argument("--plot", type=output_path, default=None, help="write a PNG figure here")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def add_arguments(parser):
    sub = parser.add_subparsers(dest="fem_command", metavar="{buckle,path,plate}", required=True)
    raw = argparse.RawDescriptionHelpFormatter
    b = sub.add_parser("buckle", help="linear buckling modes beside `symfold buckle`", formatter_class=raw,
                       description="Linear buckling (*BUCKLE) of the shell origami: the lowest --modes factors, "
                       "each mode\nclassified (overlaid: the strips move together; symmetric: mirror images; "
                       "other) with\nc = P/(pi D omega kg^2) beside `symfold buckle`, and the same on a half "
                       "mesh as an error\nbar. --convergence refines twice more; --width-sweep runs omega kg = "
                       "1/3 ... 1/48 and\nextrapolates to omega -> 0 (--plot: modes, or c against omega kg).")
    _geometry(b)
    b.add_argument("--modes", type=int, default=None, help="buckling factors to compute (default 4)")
    b.add_argument("--convergence", action="store_true", help="also refine the mesh twice (observed order)")
    b.add_argument("--width-sweep", action="store_true", help="omega kg = 1/3 ... 1/48 (h/omega kept) and the "
                   "extrapolation omega -> 0 instead of one width")
    b.add_argument("--deck", type=output_path, default=None, help="also write the CalculiX deck (.inp) here")
    p = sub.add_parser("path", help="nonlinear load-shortening path beside `symfold path`", formatter_class=raw,
                       description="Geometrically nonlinear (*STATIC, NLGEOM) end shortening of the shell origami "
                       "from the\nlowest --mode buckling shape (amplitude --imperfection x h); the load c(dy) "
                       "beside\n`symfold path --mode MODE` (reduced model, omega -> 0). --plot draws both.")
    _geometry(p)
    p.add_argument("--mode", default="overlaid", help="overlaid | symmetric: the imperfection's mode")
    p.add_argument("--max-shortening", type=float, default=None, help="end shortening, units 1/kg (default 0.5)")
    p.add_argument("--increments", type=int, default=None, help="at least this many increments (default 50)")
    p.add_argument("--imperfection", type=float, default=None, help="initial mode amplitude / h (default 0.05)")
    p.add_argument("--extrapolate", action="store_true", help="also run 2 x the imperfection and report "
                   "2 c(xi) - c(2 xi), the perfect sheet")
    p.add_argument("--constraint", default="auto", help="auto (symmetric runs mirror-constrained) | none | mode")
    p.add_argument("--check-contact", action="store_true", help="each increment's strips tested for crossings")
    q = sub.add_parser("plate", help="check: simply supported plate, k pi^2 D / b^2", formatter_class=raw,
                       description="The same deck writer, ccx run and readers on a closed form: a simply "
                       "supported a x b\nplate compressed along a, N_cr = k pi^2 D / b^2 (Kirchhoff's hard "
                       "support unless\n--soft-support).")
    q.add_argument("--json", action="store_true", default=argparse.SUPPRESS, help="print the result as JSON")
    q.add_argument("--length", type=float, default=1.0, help="plate length a along the load (default 1)")
    q.add_argument("--width", type=float, default=1.0, help="plate width b (default 1)")
    q.add_argument("--thickness", type=float, default=0.003,
                   help="thickness h, 1e-4 to 1/4 of the shorter side (default 0.003)")
    q.add_argument("--poisson", type=float, default=0.3,
                   help="Poisson's ratio, strictly between -1 and 0.5 (default 0.3)")
    q.add_argument("--mesh", type=_pair, default=(16, 16), help="NX,NY elements, NX x NY at most 6000 (default 16,16)")
    q.add_argument("--elements", default="S8R", help="S8R (default) or S4")
    q.add_argument("--soft-support", action="store_true", help="w = 0 only (edges free to twist)")


def _given(**options) -> dict:
    """The options given on the command line: the others keep the library's defaults (one place defines them)."""
    return {name: value for name, value in options.items() if value is not None}


def _options(args):
    from symfold.fem import load_curve

    return {"radius": args.radius, "width": args.width, "thickness": args.thickness, "poisson": args.poisson,
            "youngs": args.youngs, "mesh": args.mesh, "compare": not args.no_compare, "threads": args.threads,
            "curve": load_curve(args.curve) if args.curve is not None else None,
            **_given(elements=args.elements, timeout_s=args.timeout)}


def run(args) -> int:
    from symfold.fem.run import DEFAULT_TIMEOUT_S, check_run_options

    try:
        # before any work (plate has neither option: the defaults)
        check_run_options(DEFAULT_TIMEOUT_S if getattr(args, "timeout", None) is None else args.timeout,
                          getattr(args, "threads", None))
        if args.fem_command != "plate":
            args.arc_angle = arc_angle_option(args)
            if args.radius is not None and args.curve is not None:
                raise SpecError("--radius", "does not apply with --curve (the curve file sets the radius); give one "
                                            "of them")
            args.radius = 1.0 if args.radius is None else args.radius
        return _run(args, getattr(args, "json", False))
    except SpecError as error:
        if error.field.startswith("--") or "." in error.field:  # an option, or a field of the curve file
            raise
        if getattr(args, "curve", None) is not None and error.field in ("title", "length_unit"):
            raise SpecError("--curve", str(error)) from None
        raise SpecError(f"--{error.field.replace('_', '-')}", str(error).split(": ", 1)[-1]) from None


def _run(args, as_json: bool) -> int:
    from symfold import fem
    from symfold.fem import plots, report, study
    from symfold.fem.path import trace_path
    from symfold.fem.plate import plate_buckling

    if args.fem_command == "plate":
        r = plate_buckling(args.length, args.width, args.thickness, args.poisson, mesh=args.mesh,
                           elements=args.elements, hard_support=not args.soft_support)
        print(r.to_json() if as_json else f"plate {r.length:g} x {r.width:g}, {r.elements} {r.mesh}: k = "
              f"{r.buckling_coefficient:.6f} (closed form {r.closed_form_coefficient:.6f}, {r.half_waves} "
              f"half-waves), relative error {r.relative_error:+.2e}")
        return 0
    options = _options(args)
    if args.fem_command == "path":
        r = trace_path(args.mode, args.arc_angle, extrapolate=args.extrapolate, constraint=args.constraint,
                       show_progress=not args.quiet, check_contact=args.check_contact, **options,
                       **_given(max_shortening=args.max_shortening, increments=args.increments,
                                imperfection=args.imperfection))
        if args.plot is not None:
            plots.plot_paths([r], args.plot)
        print(r.to_json() if as_json else report.path_text(r))
        return 0
    if args.width_sweep:
        curve = options.pop("curve")
        if curve is not None:
            options["radius"] = curve.radius
        width = args.width or (curve.width if curve is not None else None) or options["radius"] / 3
        ratio = args.thickness / width if args.thickness is not None else study.DEFAULT_THICKNESS_RATIO
        for key in ("width", "thickness", "youngs"):
            options.pop(key)
        s = study.width_sweep(arc_angle_deg=args.arc_angle if curve is None else curve.arc_angle_deg,
                              thickness_ratio=ratio, show_progress=not args.quiet, **options)
        if args.plot is not None:
            plots.plot_width_sweep(s, args.plot)
        print(s.to_json() if as_json else report.sweep_text(s))
        return 0
    r = fem.buckle(args.arc_angle, deck_path=args.deck, **_given(modes=args.modes), **options)
    check = study.half_mesh_check(r, threads=args.threads, **_given(timeout_s=args.timeout))
    meshes = study.refined_meshes(study.half_mesh(r.mesh))
    refined = study.mesh_convergence(r.width, r.thickness, meshes, r.arc_angle_deg,
                                     elements=r.elements, poisson=r.poisson, radius=r.radius,
                                     show_progress=not args.quiet) if args.convergence else None
    if args.plot is not None:
        plots.plot_modes(r, args.plot)
    if as_json:
        payload = {**json.loads(r.to_json()), "half_mesh_check": check}
        if refined is not None:
            payload["mesh_convergence"] = json.loads(refined.to_json())
        print(json.dumps(payload, indent=2))
        return 0
    print(report.buckling_text(r, check, refined))
    return 0
