"""Fold a spec: every branch of a two-strip origami, its mesh report, and the files a user keeps (Section 2).

``fold_spec`` builds the crease and each configuration (σL, δL, σR, δR) of a ``FoldSpec``;
``write_results`` writes the branch folders (OBJ, SVG, FOLD, report) and the PNG atomically.
"""
from __future__ import annotations

import contextlib
import os
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from symfold import forked, validate
from symfold.atomic import publish_folder, staging_folder
from symfold.errors import GeometryError, OutputError, SpecError
from symfold.geometry import export, figures, pattern
from symfold.geometry.export import degenerate_mode  # noqa: F401  (its home is export; named here too)
from symfold.geometry.fold import fold_all
from symfold.geometry.spec import load_spec
from symfold.progress import progress
from symfold.results import Result, internal, jsonable, to_json

FILES = ("folded.obj", "flat.obj", "flat.svg", "folded.fold", "report.json")


FIGURE = "configurations.png"


@dataclass(frozen=True)
class BranchResult(Result):
    """One folded configuration with its mesh diagnostics (``to_dict()`` is the branch's report)."""

    origami: object = internal()  # symfold.geometry.fold.FoldedOrigami
    report: dict = field(default_factory=dict)

    @property
    def name(self) -> str:
        return self.origami.branch.name

    def to_dict(self) -> dict:
        return self.report


@dataclass(frozen=True)
class FoldResults(Result):
    """Every branch built from one spec (the Python counterpart of ``symfold fold``); ``to_dict()`` is its report."""

    spec: object  # symfold.geometry.spec.FoldSpec
    crease: object  # symfold.geometry.fold.Crease
    branches: tuple  # of BranchResult, in the spec's order
    wall_time_s: float
    report: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> BranchResult:
        for result in self.branches:
            if result.name == name:
                return result
        raise KeyError(name)

    def to_dict(self) -> dict:
        return self.report


def _branch_report(origami, spec) -> dict:
    mesh = export.sheet_mesh(origami)
    arrays = export.fold_arrays(origami)
    assignments = arrays["assignment"].tolist()
    low, high = export.crease_fold_angle_range(origami)
    joins = arrays["fold_angle"][arrays["assignment"] == "J"]
    lengths = export.face_edge_lengths(mesh)
    flat_length = lengths[1]
    isometry = export.edge_length_error(mesh, lengths)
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
            "crease_fold_angle_deg": {"min": low, "max": high},
            "join_edges": int(joins.size),
            "join_fold_angle_max_deg": float(np.abs(joins).max()) if joins.size else 0.0,
            "coincident_flanks": bool(arrays["coincident_flanks"]),
            "face_orders": int(len(arrays["face_orders"])),
        },
        "isometry": {
            "max_edge_length_error": isometry,
            "max_relative_edge_length_error": float(isometry / max(flat_length.max(), 1e-300)),
            "note": "|folded − flat| edge lengths of the triangulation (chords); shrinks as O(h^3) with the mesh",
        },
    }


def fold_spec(spec, show_progress: bool = False) -> FoldResults:
    """Build every branch of a ``FoldSpec`` (no files): the crease, each FoldedOrigami and its report."""
    if isinstance(spec, (str, os.PathLike)):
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
    return fold_spec(load_spec(path).with_mesh(**overrides))


def write_results(results: FoldResults, out: Path, figure: bool = True, pdf: bool = False, paper: str | None = "A4",
                  glue_tabs: bool = False, tick_spacing: float | None = None, fold_flavors=()) -> list[Path]:
    """Write every branch folder (and the PNG) into ``out``: built beside it, then swapped in at once, so
    that ``out`` holds either its old content or the new result, whatever happens (symfold.atomic).

    ``pdf`` adds ``flat.pdf`` per branch (the cutting pattern at true scale, tiled onto ``paper`` pages,
    or one page of its own size for ``paper=None``); ``glue_tabs`` adds glue tabs to the right piece;
    ``tick_spacing`` (spec unit) sets the registration ticks' spacing; each of ``fold_flavors``
    (``export.FOLD_FLAVORS``: "origami-simulator") adds its FOLD file beside folded.fold.
    """
    if paper is not None:
        paper = validate.choice(paper, "paper", tuple(pattern.PAPER_SIZES_MM))
    if tick_spacing is not None:
        tick_spacing = validate.number(tick_spacing, "tick_spacing", positive=True)
        longest = max((float(r.origami.left.s[-1]) for r in results.branches), default=0.0)
        try:  # before anything is written
            pattern.check_tick_spacing(longest, tick_spacing, results.spec.length_unit)
        except ValueError as error:
            raise SpecError("tick_spacing", str(error)) from None
    flavors = tuple(dict.fromkeys(validate.choice(f, "fold_flavor", export.FOLD_FLAVORS) for f in fold_flavors))
    for flavor in flavors:  # the client's limits, before anything is written
        for result in results.branches:
            try:
                export.check_fold_flavor(result.origami, flavor)
            except ValueError as error:
                raise SpecError("fold_flavor", f"{flavor}: {error}") from None

    out = Path(out)
    staging = staging_folder(out)
    written = []
    names = FILES + (("flat.pdf",) if pdf else ()) + tuple(export.FOLD_FLAVORS[f] for f in flavors)
    drawing = None
    try:
        spec = results.spec
        unit = spec.length_unit
        if figure:  # the PNG (matplotlib's import and the 3D drawing) on another core while the files are written
            strips = ((spec.left_interface, spec.left_outer), (spec.right_interface, spec.right_outer))
            def draw():
                figures.plot_configurations([r.origami for r in results.branches], staging / FIGURE,
                                            title=spec.title, unit=unit, strips=strips)

            drawing = forked.start(draw)
        for result in results.branches:
            folder = staging / result.name
            folder.mkdir()
            export.write_folded_obj(result.origami, folder / "folded.obj")
            export.write_flat_obj(result.origami, folder / "flat.obj")
            pattern.write_flat_svg(result.origami, folder / "flat.svg", unit, title=spec.title,
                                   tick_spacing=tick_spacing, glue_tabs=glue_tabs)
            if pdf:
                pattern.write_flat_pdf(result.origami, folder / "flat.pdf", unit, paper=paper, title=spec.title,
                                       tick_spacing=tick_spacing, glue_tabs=glue_tabs)
            export.write_fold(result.origami, folder / "folded.fold", unit)
            for flavor in flavors:
                export.write_flavored_fold(result.origami, folder / export.FOLD_FLAVORS[flavor], flavor, unit)
            (folder / "report.json").write_text(to_json(result.report) + "\n")
        if drawing is not None:
            job, drawing = drawing, None
            try:
                job.result()
            except forked.ChildLost:  # the child died without a word (native code): draw here instead
                draw()
        publish_folder(staging, out)  # everything exists: swap it into place (merged with out's other items)
        staging = None
        for result in results.branches:
            written += [out / result.name / name for name in names]
        if figure:
            written.append(out / FIGURE)
        return written
    except OSError as error:
        raise OutputError("--out", f"cannot write {out}: {error.strerror or error}") from None
    finally:
        if drawing is not None:  # the files failed: the figure is not wanted
            drawing.cancel()
        if staging is not None and staging.exists():
            shutil.rmtree(staging, ignore_errors=True)
