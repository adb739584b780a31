"""``symfold fold``: fold two reference strips onto a 3D crease and write every configuration (Section 2)."""
from __future__ import annotations

import contextlib
import math
import os
import shutil
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from symfold.errors import GeometryError, SpecError
from symfold.results import jsonable, to_json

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
  flat.svg     the cutting pattern at true scale in millimetres: outlines, crease (red mountain,
               blue valley), generators
  folded.fold  FOLD v1.1 JSON of the folded sheet, crease edges assigned M or V with fold angles
  report.json  admissibility (min kappa - |kappa_g| per side), crossing generators, how the domain
               was cut, isometry error of the mesh
plus configurations.png (all built branches from one viewpoint) in --out.

Everything is written to a temporary folder first and moved into place only when all of it
succeeded: a bad spec or an impossible fold leaves no partial output. Exit code 2 on bad input.
Example:  symfold fold examples/helical_crease.toml --out folded/
"""

FILES = ("folded.obj", "flat.obj", "flat.svg", "folded.fold", "report.json")
FIGURE = "configurations.png"


def add_arguments(parser):
    parser.add_argument("spec", type=Path, help="the TOML spec file")
    parser.add_argument("--out", type=Path, required=True, help="output folder (created if missing)")
    parser.add_argument("--branch", action="append", default=None, metavar="NAME",
                        help="build only this branch (repeatable; a Branch name such as the folder names, or 'all')")
    parser.add_argument("--stations", type=int, default=None, metavar="N",
                        help="crease stations (overrides mesh.stations)")
    parser.add_argument("--points-per-generator", type=int, default=None, metavar="M",
                        help="points along each generator (overrides mesh.points_per_generator)")
    parser.add_argument("--no-figure", action="store_true", help="skip the PNG (faster)")


# --------------------------------------------------------------------------------------------------
# Python API
# --------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class BranchResult:
    """One folded configuration with its mesh diagnostics."""

    origami: object  # symfold.fold.FoldedOrigami
    report: dict

    @property
    def name(self) -> str:
        return self.origami.branch.name

    def to_dict(self):
        return self.report


@dataclass(frozen=True)
class FoldResults:
    """Every branch built from one spec (the Python counterpart of ``symfold fold``)."""

    spec: object  # symfold.spec.FoldSpec
    crease: object  # symfold.fold.Crease
    branches: tuple  # of BranchResult, in the spec's order
    wall_time_s: float
    report: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> BranchResult:
        for result in self.branches:
            if result.name == name:
                return result
        raise KeyError(name)

    def to_dict(self):
        return self.report

    def to_json(self) -> str:
        return to_json(self.report)


def _branch_report(origami, spec) -> dict:
    from symfold import export

    mesh = export.sheet_mesh(origami)
    arrays = export.fold_arrays(origami)
    assignments = arrays["assignment"].tolist()
    crease_angles = arrays["fold_angle"][np.isin(arrays["assignment"], ["M", "V"])]
    flat_edges = np.concatenate([mesh.faces[:, [0, 1]], mesh.faces[:, [1, 2]], mesh.faces[:, [2, 0]]])
    flat_length = np.linalg.norm(mesh.flat[flat_edges[:, 0]] - mesh.flat[flat_edges[:, 1]], axis=1)
    isometry = export.edge_length_error(mesh)
    b = origami.branch
    return {
        "branch": b.name,
        "signs": {"sigma_left": b.sigma_left, "delta_left": b.delta_left,
                  "sigma_right": b.sigma_right, "delta_right": b.delta_right},
        "fold": jsonable(origami.report),
        "mesh": {
            "vertices": int(mesh.folded.shape[0]),
            "faces": int(mesh.faces.shape[0]),
            "fold_vertices": int(len(arrays["vertices"])),
            "fold_edges": int(len(arrays["edges"])),
            "crease_edges": {"mountain": assignments.count("M"), "valley": assignments.count("V")},
            "crease_fold_angle_deg": {
                "min": float(crease_angles.min()) if crease_angles.size else None,
                "max": float(crease_angles.max()) if crease_angles.size else None},
        },
        "isometry": {
            "max_edge_length_error": isometry,
            "max_relative_edge_length_error": float(isometry / max(flat_length.max(), 1e-300)),
            "note": "|folded − flat| edge lengths of the triangulation (chords); shrinks as O(h^3) with the mesh",
        },
    }


def fold_spec(spec, show_progress: bool = False) -> FoldResults:
    """Build every branch of a ``FoldSpec`` (no files): the crease, each FoldedOrigami and its report."""
    from symfold.fold import fold_all
    from symfold.progress import progress

    if isinstance(spec, (str, os.PathLike)):
        from symfold.spec import load_spec

        spec = load_spec(spec)
    start = time.perf_counter()
    crease = spec.crease()
    with _spec_fields():
        origamis = fold_all(crease, spec.left_interface, spec.left_outer, spec.right_interface, spec.right_outer,
                            spec.branches, points_per_generator=spec.points_per_generator)
    fold_time = time.perf_counter() - start
    results = [BranchResult(origami=origami, report=_branch_report(origami, spec))
               for origami in progress(origamis, desc="fold", enabled=show_progress)]
    wall = time.perf_counter() - start
    report = {
        "spec": spec.to_dict(),
        "crease": {
            "length": float(crease.s[-1]), "stations": int(crease.s.size),
            "curvature": {"min": float(np.min(crease.curvature)), "max": float(np.max(crease.curvature))},
            "torsion": {"min": float(np.min(crease.torsion)), "max": float(np.max(crease.torsion))},
        },
        "branches": {r.name: r.report for r in results},
        "fold_time_s": fold_time,
        "wall_time_s": wall,
    }
    return FoldResults(spec=spec, crease=crease, branches=tuple(results), wall_time_s=wall, report=report)


@contextlib.contextmanager
def _spec_fields():
    """Re-raise the fold's GeometryError with the spec's field names (left_outer -> left.outer)."""
    try:
        yield
    except GeometryError as error:
        names = {"left_interface": "left.interface", "left_outer": "left.outer",
                 "right_interface": "right.interface", "right_outer": "right.outer"}
        if error.field in names:
            text = str(error)
            prefix = error.field + (f" at s = {error.station:.6g}" if error.station is not None else "") + ": "
            if text.startswith(prefix):
                text = text[len(prefix):]
            raise GeometryError(text, station=error.station, field=names[error.field]) from None
        raise


def fold_file(path, **overrides) -> FoldResults:
    """``fold_spec(load_spec(path))`` with optional stations / points_per_generator / branches overrides."""
    from symfold.spec import load_spec

    return fold_spec(load_spec(path).with_mesh(**overrides))


def write_results(results: FoldResults, out: Path, figure: bool = True) -> list[Path]:
    """Write every branch folder (and the PNG) atomically: into a temporary folder, then moved into ``out``."""
    from symfold import export

    out = Path(out)
    parent = out.parent if str(out.parent) else Path(".")
    parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".symfold-fold-", dir=parent))
    umask = os.umask(0)
    os.umask(umask)
    staging.chmod(0o777 & ~umask)  # mkdtemp makes it private; the result is an ordinary folder
    written = []
    try:
        unit = results.spec.length_unit
        for result in results.branches:
            folder = staging / result.name
            folder.mkdir()
            export.write_folded_obj(result.origami, folder / "folded.obj")
            export.write_flat_obj(result.origami, folder / "flat.obj")
            export.write_flat_svg(result.origami, folder / "flat.svg", unit)
            export.write_fold(result.origami, folder / "folded.fold", unit)
            (folder / "report.json").write_text(to_json(result.report) + "\n")
        if figure:
            export.plot_configurations([r.origami for r in results.branches], staging / FIGURE,
                                       title=results.spec.title)
        # everything exists: move into place
        if not out.exists():
            os.replace(staging, out)
            staging = None
        else:
            if not out.is_dir():
                raise SpecError("--out", f"{out} exists and is not a folder")
            for item in sorted(staging.iterdir()):
                target = out / item.name
                if target.is_dir():
                    shutil.rmtree(target)
                elif target.exists():
                    target.unlink()
                os.replace(item, target)
        for result in results.branches:
            written += [out / result.name / name for name in FILES]
        if figure:
            written.append(out / FIGURE)
        return written
    finally:
        if staging is not None and staging.exists():
            shutil.rmtree(staging, ignore_errors=True)


def run(args) -> int:
    from symfold.spec import load_spec

    if args.stations is not None and args.stations < 3:
        raise SpecError("--stations", f"must be at least 3, got {args.stations}")
    if args.points_per_generator is not None and args.points_per_generator < 2:
        raise SpecError("--points-per-generator", f"must be at least 2, got {args.points_per_generator}")
    spec = load_spec(args.spec)
    try:
        spec = spec.with_mesh(args.stations, args.points_per_generator, args.branch)
    except SpecError as error:
        if error.field.startswith("branches"):
            raise SpecError("--branch", str(error).split(": ", 1)[-1]) from None
        raise
    results = fold_spec(spec, show_progress=not args.json)
    written = write_results(results, args.out, figure=not args.no_figure)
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


# --------------------------------------------------------------------------------------------------
# The degenerate case: which branch is which mode
# --------------------------------------------------------------------------------------------------

def degenerate_mode(origami, tolerance: float = 1e-8) -> dict:
    """Classify a configuration: symmetric D_R − r = (I − 2b⊗b)(D_L − r), overlaid D_R = D_L, or neither."""
    left = np.asarray(origami.left.vertices, dtype=float)
    right = np.asarray(origami.right.vertices, dtype=float)
    r = np.asarray(origami.crease.position, dtype=float)
    b = np.asarray(origami.crease.binormal, dtype=float)
    scale = max(float(np.ptp(np.concatenate([left.reshape(-1, 3), right.reshape(-1, 3)]), axis=0).max()), 1e-300)
    if left.shape == right.shape:
        dl, dr = left - r[:, None, :], right - r[:, None, :]
    else:  # compare the unit generators
        dl = np.asarray(origami.left.generator, dtype=float)[:, None, :]
        dr = np.asarray(origami.right.generator, dtype=float)[:, None, :]
        scale = 1.0
    mirrored = dl - 2.0 * np.einsum("ijk,ik->ij", dl, b)[..., None] * b[:, None, :]
    symmetric = float(np.max(np.linalg.norm(dr - mirrored, axis=-1))) / scale
    overlaid = float(np.max(np.linalg.norm(dr - dl, axis=-1))) / scale
    mode = "symmetric" if symmetric < tolerance else ("overlaid" if overlaid < tolerance else "neither")
    return {"mode": mode, "symmetric_residual": symmetric, "overlaid_residual": overlaid}


# --------------------------------------------------------------------------------------------------
# symfold reproduce: the geometry section
# --------------------------------------------------------------------------------------------------

def general_case_spec():
    """A general two-strip example (Fig. 1 analogue): a helical crease on strips of unequal geodesic curvature."""
    from symfold.spec import parse_spec

    return parse_spec(GENERAL_CASE, source="symfold reproduce: general case")


def degenerate_case_spec():
    """The degenerate case (Fig. 3 analogue): symmetric reference arcs, planar circular crease."""
    from symfold.spec import parse_spec

    return parse_spec(DEGENERATE_CASE, source="symfold reproduce: degenerate case")


# The reproduction cases (the paper prints no dimensions for Figs. 1 and 3; these are ours).
GENERAL_CASE = {
    "title": "four configurations of one crease on two strips of unequal geodesic curvature (Fig. 1b analogue)",
    "crease": {"type": "curvature_torsion", "length": 6.0, "curvature": "1 + 0.2*sin(s)",
               "torsion": "0.35 + 0.1*cos(s/2)"},
    "left": {"interface": {"type": "arc", "curvature": 0.5},
             "outer": {"type": "offset", "distance": 0.5}},
    "right": {"interface": {"type": "arc", "curvature": -0.3, "start": [0.0, -0.2]},
              "outer": {"type": "offset", "distance": 0.5}},
    "mesh": {"stations": 200, "points_per_generator": 20},
}

DEGENERATE_CASE = {
    "title": "degenerate case: symmetric arcs, planar crease (Fig. 3 analogue)",
    "crease": {"type": "curvature_torsion", "length": 3.0, "curvature": 0.8, "torsion": 0.0},
    "left": {"interface": {"type": "arc", "curvature": 0.5},
             "outer": {"type": "offset", "distance": 0.6}},
    "right": {"interface": {"type": "arc", "curvature": -0.5},
              "outer": {"type": "offset", "distance": 0.6}},
    "mesh": {"stations": 200, "points_per_generator": 20},
}


def isometry_study(spec, branch, levels=(25, 50, 100, 200)):
    """Isometry error of the triangulation as the mesh is refined (stations and generator points doubled)."""
    from symfold import export
    from symfold.fold import fold

    rows = []
    for n in levels:
        crease = spec.crease(n)
        m = max(3, int(round(n * spec.points_per_generator / spec.stations)))
        origami = fold(crease, spec.left_interface, spec.left_outer, spec.right_interface, spec.right_outer,
                       branch, points_per_generator=m)
        rows.append({"stations": n, "points_per_generator": m,
                     "max_edge_length_error": export.edge_length_error(export.sheet_mesh(origami))})
    for previous, row in zip(rows, rows[1:]):
        ratio = previous["max_edge_length_error"] / max(row["max_edge_length_error"], 1e-300)
        row["observed_order"] = math.log2(ratio) if ratio > 0 else None
    return rows


def reproduce_section(outdir: Path, show_progress: bool) -> dict:
    """Fig. 1b and Fig. 3 analogues, admissibility, isometry convergence and the degenerate-mode table."""
    from symfold import export
    from symfold.progress import progress

    folder = Path(outdir) / "geometry"
    folder.mkdir(parents=True, exist_ok=True)
    steps = progress(total=4, desc="geometry", enabled=show_progress)
    general = fold_spec(general_case_spec())
    steps.update()
    export.plot_configurations([r.origami for r in general.branches], folder / "four_configurations.png",
                               title=GENERAL_CASE["title"])
    steps.update()
    degenerate = fold_spec(degenerate_case_spec())
    modes = {r.name: degenerate_mode(r.origami) for r in degenerate.branches}
    symmetric = next((r.origami for r in degenerate.branches if modes[r.name]["mode"] == "symmetric"), None)
    overlaid = next((r.origami for r in degenerate.branches if modes[r.name]["mode"] == "overlaid"), None)
    files = ["geometry/four_configurations.png"]
    if symmetric is not None and overlaid is not None:
        spec = degenerate.spec
        export.plot_degenerate(((spec.left_interface, spec.left_outer), (spec.right_interface, spec.right_outer)),
                               symmetric, overlaid, folder / "degenerate_case.png")
        files.append("geometry/degenerate_case.png")
    steps.update()
    study = isometry_study(general.spec, general.branches[0].origami.branch)
    steps.update()
    steps.close()

    paper_symmetric = {(1, -1, -1, -1), (-1, 1, 1, 1)}
    paper_overlaid = {(1, -1, 1, 1), (-1, 1, -1, -1)}

    def signs(name):
        s = degenerate[name].report["signs"]
        return (s["sigma_left"], s["delta_left"], s["sigma_right"], s["delta_right"])

    lines = ["The paper prints no dimensions for Figs. 1 and 3; the cases below are ours (crease length, "
             "curvatures in units of one length). Figures: `geometry/four_configurations.png` (Fig. 1b analogue), "
             "`geometry/degenerate_case.png` (Fig. 3 analogue).", "",
             f"**General case** — {GENERAL_CASE['title']}: crease κ = 1 + 0.2 sin s, τ = 0.35 + 0.1 cos(s/2), "
             "length 6; left interface an arc κg = 0.5, right interface an arc κg = −0.3, strips 0.5 wide. "
             "Admissibility per side: min(κ − |κg|) (must be > 0), generators cut where neighbours would "
             "cross inside the strip (ũ < ū, eq:threshold) and at the strip's straight ends.", "",
             "| branch (σL, δL, σR, δR) | min(κ − |κg|) L / R | cut by ũ L / R | cut at ends L / R "
             "| area kept L / R | max edge-length error | crease M/V edges |",
             "|---|---|---|---|---|---|---|"]
    for result in general.branches:
        r = result.report
        fold_report = r["fold"]
        def pair(key, fmt=_fmt):
            return f"{fmt(_find(fold_report, 'left', key))} / {fmt(_find(fold_report, 'right', key))}"

        lines.append(f"| {_tuple(r['signs'])} | {pair('min_curvature_margin')} | "
                     f"{pair('cut_by_crossing_threshold')} | {pair('cut_by_strip_ends')} | "
                     f"{pair('area_fraction_kept', lambda v: '—' if v is None else f'{v:.3f}')} | "
                     f"{r['isometry']['max_edge_length_error']:.2e} | "
                     f"{r['mesh']['crease_edges']['mountain']}/{r['mesh']['crease_edges']['valley']} |")
    lines += ["", "Isometry of the triangulated flanks (edge lengths folded vs flat) as stations and generator "
                  f"points are doubled together (branch {general.branches[0].name}); chords of a developable "
                  "surface differ from their flat lengths at O(h³):", "",
              "| stations | points per generator | max edge-length error | observed order |", "|---|---|---|---|"]
    for row in study:
        order = row.get("observed_order")
        lines.append(f"| {row['stations']} | {row['points_per_generator']} | {row['max_edge_length_error']:.3e} | "
                     f"{'' if order is None else f'{order:.2f}'} |")
    lines += ["", "**Degenerate case** — " + DEGENERATE_CASE["title"] + ": planar circular crease κ = 0.8, "
              "reference arcs κgL = −κgR = 0.5. Each branch is classified by computing the residuals of "
              "D_R − r = (I − 2b⊗b)(D_L − r) (symmetric) and D_R = D_L (overlaid) over every mesh vertex "
              "(relative to the mesh size):", "",
              "| branch (σL, δL, σR, δR) | symmetric residual | overlaid residual | computed mode | paper (Fig. 3 caption) |",
              "|---|---|---|---|---|"]
    agree = True
    for name, mode in modes.items():
        key = signs(name)
        paper = "symmetric" if key in paper_symmetric else ("overlaid" if key in paper_overlaid else "—")
        agree &= paper == mode["mode"]
        lines.append(f"| {_tuple(degenerate[name].report['signs'])} | {mode['symmetric_residual']:.1e} | "
                     f"{mode['overlaid_residual']:.1e} | {mode['mode']} | {paper} |")
    lines += ["", "The computed identification " + ("agrees with" if agree else "**differs from**") +
              " the caption of Fig. 3" + ("." if agree else
              ": the caption's two lists are swapped (derivations/ERRATA.md, Geometry 1: with κgR = −κgL, "
              "αR = π − αL, so the mirror image needs σR = σL).")]
    return {"title": "Geometry: the four configurations (Section 2, Figs. 1 and 3)",
            "markdown": "\n".join(lines), "files": files,
            "general_case": {name: r.report for name, r in zip([b.name for b in general.branches], general.branches)},
            "degenerate_modes": modes, "degenerate_modes_agree_with_paper": agree,
            "isometry_convergence": study}


def _tuple(signs):
    return "({:+d}, {:+d}, {:+d}, {:+d})".format(signs["sigma_left"], signs["delta_left"],
                                                 signs["sigma_right"], signs["delta_right"])


def _fmt(value):
    return "—" if value is None else f"{value:.4g}"


def _find(report, side, key):
    """A per-side number from the fold report, wherever fold.py puts it (report[side][key] or report[key])."""
    if isinstance(report, dict):
        sub = report.get(side)
        if isinstance(sub, dict) and key in sub:
            return sub[key]
        for value in report.values():
            if isinstance(value, dict):
                found = _find(value, side, key)
                if found is not None:
                    return found
    return None
