"""``symfold fold``: fold two reference strips onto a 3D crease and write every configuration (Section 2)."""
from __future__ import annotations

from pathlib import Path

from symfold.atomic import check_output
from symfold.cli.options import output_path
from symfold.errors import SpecError

NAME = "fold"
ORDER = 10
HELP = "fold two reference strips onto a crease: OBJ, SVG, FOLD and PNG of each configuration"
DESCRIPTION = """\
Read a TOML spec (docs/spec.md: the interface curves R1, R2 and outer boundaries of the two reference
strips, the deformed crease r(s) as sampled points or curvature and torsion, the branches and the mesh)
and build each branch (sigma_L, delta_L, sigma_R, delta_R) of the folded origami (paper, Section 2).

For every branch a folder named after the branch is written into --out with
  folded.obj   the two flanks in 3D (left flank then right flank)
  flat.obj     the same vertices in the reference plane z = 0, same order and faces (cutting pattern)
  flat.svg     the cutting pattern at true scale in millimetres: title and legend, the two pieces
               (cut outlines, crease red mountain / blue valley, generators, strip labels), numbered
               registration ticks at equal crease arclength on both interfaces (glue tick k to tick
               k), a 10 mm scale bar; --glue-tabs adds tabs to the right piece
  flat.pdf     with --pdf: the same pattern at true scale, tiled onto --paper pages (A4, A3,
               letter; 'none': one page of the pattern's size) with 10 mm overlaps, corner marks
               and a 50 mm check bar on every page (print at 100 %)
  folded.fold  FOLD 1.2 JSON of the folded sheet: crease edges M or V with fold angles,
               triangulation edges J (join) with their true dihedral angles, boundary B;
               faceOrders for coincident faces (the overlaid mode)
  origami_simulator.fold
               with --fold-flavor origami-simulator: the same sheet for Origami Simulator,
               which predates FOLD 1.2's J edges: triangulation edges F with their dihedral
               angles, crease M/V, boundary B (same vertices, faces and fold angles);
               open it there with File > Import (docs/geometry.md)
  report.json  admissibility (min kappa - |kappa_g| per side), crossing generators, how the domain
               was cut, isometry error of the mesh
plus configurations.png (all built branches from one viewpoint) in --out, and with --html view.html:
one self-contained page (plotly's JavaScript inside; opens offline) to turn every configuration by hand,
the flanks, crease and generators in 3D above each flat pattern.

Everything is written to a temporary folder first and moved into place only when all of it
succeeded: a bad spec or an impossible fold leaves no partial output. Exit code 2 on bad input.
Examples: symfold fold examples/helical_crease.toml --out folded/
          symfold fold examples/degenerate_arcs.toml --out folded/ --pdf --paper A4 --glue-tabs
          symfold fold examples/helical_crease.toml --out folded/ --fold-flavor origami-simulator
          symfold fold examples/helical_crease.toml --out folded/ --html
"""


def add_arguments(parser):
    parser.add_argument("spec", type=Path, help="the TOML spec file")
    parser.add_argument("--out", type=output_path, required=True, help="output folder (created if missing)")
    parser.add_argument("--branch", action="append", default=None, metavar="NAME",
                        help="build only this branch (repeatable; a Branch name such as the folder names, or 'all')")
    parser.add_argument("--stations", type=int, default=None, metavar="N",
                        help="crease stations (overrides mesh.stations)")
    parser.add_argument("--points-per-generator", type=int, default=None, metavar="M",
                        help="points along each generator (overrides mesh.points_per_generator)")
    parser.add_argument("--no-figure", action="store_true", help="skip the PNG (faster)")
    parser.add_argument("--pdf", action="store_true", help="also write flat.pdf, the cutting pattern tiled on pages")
    parser.add_argument("--paper", default="A4", metavar="SIZE",
                        help="page size of flat.pdf: A4 (default), A3, letter, or none (one page of the pattern)")
    parser.add_argument("--glue-tabs", action="store_true", help="add glue tabs to the right piece of the pattern")
    parser.add_argument("--tick-spacing", type=float, default=None, metavar="LENGTH",
                        help="registration ticks every LENGTH of crease arclength (spec unit; default: ~15 ticks)")
    parser.add_argument("--fold-flavor", action="append", default=[], metavar="NAME", choices=("origami-simulator",),
                        help="also write the FOLD file of this client: origami-simulator (origami_simulator.fold, "
                             "triangulation edges F instead of J; at most 65535 vertices)")
    parser.add_argument("--html", action="store_true",
                        help="also write view.html into --out: every configuration and its flat pattern, interactive "
                             "(needs plotly)")


def run(args) -> int:
    from symfold.geometry.pipeline import fold_spec, write_results
    from symfold.geometry.spec import load_spec
    from symfold.results import to_json

    check_output(args.out, "--out", folder=True)  # before any work
    if args.html:
        from symfold import view

        view.require("--html")
    spec = load_spec(args.spec)
    try:
        spec = spec.with_mesh(args.stations, args.points_per_generator, args.branch)
    except SpecError as error:  # the command-line overrides are at fault, not the spec file
        options = {"branches": "--branch", "mesh.stations": "--stations",
                   "mesh.points_per_generator": "--points-per-generator"}
        option = next((o for f, o in options.items() if error.field.startswith(f)), None)
        if option is None:
            raise
        raise SpecError(option, str(error).split(": ", 1)[-1]) from None
    results = fold_spec(spec, show_progress=not args.json)
    paper = None if str(args.paper).lower() == "none" else args.paper
    try:
        written = write_results(results, args.out, figure=not args.no_figure, pdf=args.pdf, paper=paper,
                                glue_tabs=args.glue_tabs, tick_spacing=args.tick_spacing,
                                fold_flavors=args.fold_flavor)
    except SpecError as error:
        if error.field != "fold_flavor":
            raise
        raise SpecError("--fold-flavor", str(error).split(": ", 1)[-1]) from None
    if args.html:
        page = Path(args.out) / "view.html"
        view.write_page(page, view.fold_page(results, f"symfold fold {Path(args.spec).name}"))
        written = [*written, page]
    if args.json:
        print(to_json({**results.report, "files": [str(p) for p in written]}))
    else:
        for result in results.branches:
            r = result.report
            print(f"{result.name}: {r['mesh']['faces']} faces, isometry error "
                  f"{r['isometry']['max_edge_length_error']:.2e}, crease M/V edges "
                  f"{r['mesh']['crease_edges']['mountain']}/{r['mesh']['crease_edges']['valley']}")
        print(f"wrote {len(written)} files into {args.out}")
    return 0
