"""The degenerate pair's pinned compression with and without contact (docs/bistrip.md, "Contact").

The path to 0.9 of the chord (40 steps) is traced on 12, 24 and 48 graded intervals; on each, the strips'
first contact is located by bisection (symfold.bistrip.contact), and the three locations show how the contact
converges with the mesh. From the first contact on 12 intervals the path is continued with the strips'
non-penetration imposed (symfold.bistrip.contact_nlp's continuation with the sliding gaps and the corners'
separating plane of symfold.bistrip.contact_surface) until it stops. Writes the table and the figure (the load
with and without contact, the contact force, the crease stations of the rows in contact).

    python benchmarks/bistrip_contact.py [--out FILE] [--figure PNG] [--contact-only]
    python benchmarks/bistrip_contact.py --mesh-study [--out FILE]

--contact-only traces the 12-interval path alone and rewrites the part of FILE from "with contact" on, keeping
its first-contact table (the 48-interval path takes about 12 minutes). --mesh-study: the load and the contact
force on 12, 24 and 48 intervals at the same shortenings past first contact, each from a direct solve just before
it (no free path traced), written to FILE (default results/bistrip_contact_mesh.txt).
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from symfold import bistrip
from symfold.bistrip.contact_nlp import continue_with_contact, trace_contact_path
from symfold.bistrip.contact_surface import surface_attempt
from symfold.bistrip.ends import reference
from symfold.bistrip.path import trace_bistrip_path
from symfold.bistrip.problem import BistripProblem
from symfold.numerics.strategy import Collocation, SolverOptions

MESHES = (12, 24, 48)
CONTACT_MESH = 12
#: the mesh study's start (admissible on every mesh: first contact at 3.6847-3.6848) and its step
STUDY_START, STUDY_STEP = 3.6845, 0.03


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = Path(__file__).resolve().parent
    parser.add_argument("--out", type=Path, default=here / "results" / "bistrip_contact.txt")
    parser.add_argument("--figure", type=Path, default=here.parent / "docs" / "figures" / "bistrip_contact.png")
    parser.add_argument("--contact-only", action="store_true",
                        help="trace only the contact mesh; keep the first-contact table already in --out")
    parser.add_argument("--mesh-study", action="store_true", help="the contact force on three meshes")
    parser.add_argument("--contact-seconds", type=float, default=None,
                        help="begin no contact step after this many seconds (the table says where it stopped)")
    args = parser.parse_args(argv)
    if args.mesh_study:
        return mesh_study(args.out if args.out != parser.get_default("out") else
                          here / "results" / "bistrip_contact_mesh.txt", args.contact_seconds)
    parameters = bistrip.BistripParameters()
    chord = reference(parameters).chord_length
    problem = BistripProblem.build(None, parameters=parameters, ends="pinned", shortening=0.9 * chord)
    lines = [f"degenerate pair, pinned, shortening to 0.9 of the chord {chord:.6g} (40 steps); first contact:", "",
             "| intervals | first contact d | d / chord | load P | gap pair | stations | displacement bracket | "
             "time s |", "|---|---|---|---|---|---|---|---|"]
    paths = {}
    if args.contact_only:
        kept = args.out.read_text().split("\n\nwith contact")[0]
        lines = kept.split("\n")
        mesh = Collocation(intervals=CONTACT_MESH, grading=0.5)
        paths[CONTACT_MESH] = trace_bistrip_path(problem, steps=40, collocation=mesh, compare_direct=False)
    for nodes in () if args.contact_only else MESHES:
        begin = time.perf_counter()
        path = trace_bistrip_path(problem, steps=40, collocation=Collocation(intervals=nodes, grading=0.5),
                                  compare_direct=False)
        paths[nodes] = path
        first = path.first_contact
        low, high = first["displacement_bracket"]
        lines.append(f"| {nodes} | {first['end_displacement']:.6f} | {first['end_displacement'] / chord:.4f} | "
                     f"{first['load']:.6f} | {first['gap_pair']} | {first['station']:.3g} / "
                     f"{first['other_station']:.3g} | [{low:.6f}, {high:.6f}] | {time.perf_counter() - begin:.1f} |")
        print(lines[-1], flush=True)
    if not args.contact_only:
        d = [paths[n].first_contact["end_displacement"] for n in MESHES]
        lines += ["", f"differences of the first contact's d between meshes: 12-24 {abs(d[0] - d[1]):.2g}, "
                  f"24-48 {abs(d[1] - d[2]):.2g}"]
    begin = time.process_time()
    contact = continue_with_contact(paths[CONTACT_MESH], problem, nodes=CONTACT_MESH, grading=0.5,
                                    time_limit_s=args.contact_seconds, on_point=_print_point,
                                    attempt=surface_attempt)
    lines += ["", f"with contact ({CONTACT_MESH} intervals, from d = {contact.start_shortening:.6f}): "
              f"{len(contact.points)} points, {contact.stop_reason} ({time.process_time() - begin:.0f} CPU s)", "",
              "| d | d / chord | P with contact | P without (interpolated) | contact force | rows in contact | "
              "smallest gap | crease stations in contact (near s = 0; near s = L) | rulings meet inside the width "
              "(s, v / w) |", "|---|---|---|---|---|---|---|---|---|"]
    free = paths[CONTACT_MESH]
    for point in contact.points:
        without = float(np.interp(point.shortening, free.end_displacement, free.load))
        lines.append(f"| {point.shortening:.4f} | {point.shortening / chord:.4f} | {point.load:.6f} | {without:.6f} | "
                     f"{point.contact_force:.3g} | {point.active_pairs} | {point.gap:.2g} | "
                     f"{_region(point, problem.parameters.length)} | {_meet(point)} |")
    if contact.energy_check:
        lines += ["", f"energy law: max |dE/dd - P| / max P = {contact.energy_check['max_relative_difference']:.2g}"]
    text = "\n".join(lines) + "\n"
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text)
    _figure(free, contact, chord, args.figure)
    print(f"wrote {args.out} and {args.figure}")
    return 0


def _region(point, length: float) -> str:
    """The crease stations of the rows in contact as two ranges: those in the first half of the crease, the rest."""
    stations = np.array([s for pair in point.contact_stations for s in pair])
    ranges = [stations[stations < 0.5 * length], stations[stations >= 0.5 * length]]
    return "; ".join(f"{r.min():.2f}-{r.max():.2f}" if r.size else "-" for r in ranges) if stations.size else "-"


def _meet(point) -> str:
    """Where the strips' rulings meet nearest the crease inside the width (the generators crossing, ũ < w)."""
    return f"{point.generator_crossing[0]:.3g}, {point.generator_crossing[1]:.2f}" if point.generator_crossing else "-"


def _threshold(point) -> str:
    """The smallest crossing threshold ũ / w (eq:threshold) over the stations and the midpoints between them."""
    if not point.crossing_threshold:
        return "-"
    _, station, value, between = point.crossing_threshold
    return f"{value:.3g} ({station:.3g}{', between' if between else ''})"


def _rulings(point) -> str:
    """How many ruling rows were imposed and how many carry a multiplier, and the largest multiplier."""
    values = [value for _, _, value in point.ruling_multipliers]
    active = sum(value > 1e-9 for value in values)
    return f"{len(values)} ({active}) | {max(values, default=0.0):.2g}"


def _seam(point) -> str:
    """The smallest outer-edge advance across a mesh node (/ w, and where), and the seam rows imposed (carrying a
    multiplier)."""
    values = [value for _, _, value in point.seam_multipliers]
    active = sum(value > 1e-9 for value in values)
    advance = f"{point.seam_advance[2]:.2g} ({point.seam_advance[1]:.3g})" if point.seam_advance else "-"
    return f"{advance} | {len(values)} ({active})"


def _print_point(point) -> None:
    print(f"  d = {point.shortening:.5f}: P = {point.load:.6f}, contact force {point.contact_force:.3g}, "
          f"{point.active_pairs} pairs, {point.iterations} iterations", flush=True)


def mesh_study(out: Path, seconds: float | None = None) -> int:
    """P and the contact force at the same shortenings on 12, 24, 48 intervals (differences between meshes), with
    the sliding gaps and the corner pair's separating plane (symfold.bistrip.contact_surface); CPU seconds."""
    parameters = bistrip.BistripParameters()
    chord = reference(parameters).chord_length
    problem = BistripProblem.build(None, parameters=parameters, ends="pinned", shortening=STUDY_START)
    count = int(np.floor((0.9 * chord - STUDY_START) / STUDY_STEP))
    shortenings = STUDY_START + STUDY_STEP * np.arange(count + 1)
    rows = {}
    lines = [f"degenerate pair, pinned, contact (sliding gaps, the corner pair's separating plane, the threshold and "
             f"seam rows) from d = {STUDY_START} ({STUDY_START / chord:.4f} of the chord), steps of {STUDY_STEP} "
             "(halved where a step fails) towards 0.9 of the chord", "",
             "| intervals | d | d / chord | P | contact force | largest row force | rows in contact | smallest gap | "
             "crosses | smallest multiplier | rulings meet inside the width (s, v / w) | smallest ũ / w (s) | "
             "ruling rows (in contact) | largest ruling multiplier | smallest seam advance / w (s) | seam rows (in "
             "contact) | CPU s of the mesh's path |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for nodes in MESHES:
        begin = time.process_time()
        start = bistrip.solve_bistrip(None, parameters=parameters, ends="pinned", shortening=STUDY_START,
                                      collocation=Collocation(intervals=nodes, grading=0.5),
                                      solver=SolverOptions(estimate_error=False))
        path = trace_contact_path(problem, start, shortenings, nodes=nodes, grading=0.5, on_point=_print_point,
                                  attempt=surface_attempt, time_limit_s=seconds)
        rows[nodes] = {round(p.shortening, 6): p for p in path.points}
        for p in path.points:
            lines.append(f"| {nodes} | {p.shortening:.4f} | {p.shortening / chord:.4f} | {p.load:.6f} | "
                         f"{p.contact_force:.4g} | {p.largest_pair_force:.3g} | {p.active_pairs} | {p.gap:.2g} | "
                         f"{'yes' if p.crosses else 'no'} | {p.smallest_multiplier:.2g} | {_meet(p)} | "
                         f"{_threshold(p)} | {_rulings(p)} | {_seam(p)} | {time.process_time() - begin:.0f} |")
        energy = path.energy_check.get("max_relative_difference", float("nan"))
        lines.append(f"| {nodes} | stop: {path.stop_reason}; energy law max abs(dE/dd - P) / max P = {energy:.2g} "
                     "| | | | | | | | | | | | | | | |")
        print(lines[-1], flush=True)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text("\n".join(lines) + "\n")  # each mesh's rows as soon as it is done
    lines += ["", "at the shortenings every mesh reached: values on 12, 24, 48 intervals, differences (12-24, "
              "24-48) and their ratio:"]
    for d in shortenings[1:]:
        key = round(float(d), 6)
        meshes = [n for n in MESHES if key in rows[n]]
        if len(meshes) < 2:
            continue
        for name in ("load", "contact_force"):
            values = [getattr(rows[n][key], name) for n in meshes]
            differences = [a - b for a, b in zip(values[:-1], values[1:])]
            ratio = (f", ratio {differences[0] / differences[1]:.3g}" if len(differences) == 2 and differences[1]
                     else "")
            lines.append(f"  d = {d:.4f} {name} on {meshes}: {', '.join(f'{v:.6g}' for v in values)}; differences "
                         f"{', '.join(f'{x:.2g}' for x in differences)}{ratio}")
    text = "\n".join(lines) + "\n"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    print(text)
    return 0


def _figure(path, contact, chord, target: Path) -> None:
    """Three panels: the load with and without contact (an inset past first contact), the contact force, and the
    contact region (the crease stations of the rows in contact) against the shortening."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from symfold.bistrip.path_plots import draw_contact_path, draw_path

    fig, (left, middle, right) = plt.subplots(1, 3, figsize=(16.0, 5.0))
    draw_path(left, path, f"without contact ({path.solver.nodes} intervals)")
    draw_contact_path(left, contact)
    left.set_xlabel("end shortening d [length]")
    left.set_ylabel("axial load P [EI/length²] (compression > 0)")
    left.set_title("pinned compression of the degenerate pair", fontsize=10)
    left.legend(fontsize=8, loc="lower right")
    first = path.first_contact["end_displacement"]
    window = [p for p in path.points if p.end_displacement >= first - 0.4]
    if window:
        inset = left.inset_axes([0.40, 0.33, 0.36, 0.3])
        draw_path(inset, path, "", family_label=False)
        draw_contact_path(inset, contact)
        inset.set_xlim(first - 0.2, max(p.end_displacement for p in path.points) + 0.05)
        loads = [p.load for p in window]
        inset.set_ylim(min(loads) - 0.01, max(loads) + 0.01)
        inset.tick_params(labelsize=7)
        inset.set_title("past first contact", fontsize=8)
    for ax in (middle, right):
        ax.axvline(first, color="0.55", ls="--", lw=1.0, label="first contact without the constraints")
        ax.set_xlabel("end shortening d [length]")
    middle.plot(contact.shortening, [p.contact_force for p in contact.points], "-s", color="k", ms=3, mfc="none",
                label="with contact")
    middle.set_ylabel("contact force: sum of the gap multipliers [EI/length²]")
    middle.set_title("contact force past first contact", fontsize=10)
    middle.legend(fontsize=8, loc="upper left")
    length = float(contact.parameters.length)
    for point in contact.points:
        stations = np.array(point.contact_stations, dtype=float).ravel()
        near = stations[stations < 0.5 * length]
        far = length - stations[stations >= 0.5 * length]
        right.plot(np.full(near.size, point.shortening), near, "o", color="k", ms=4, mfc="none", mew=0.8)
        right.plot(np.full(far.size, point.shortening), far, "+", color="tab:red", ms=5, mew=0.9)
    right.plot([], [], "o", color="k", ms=4, mfc="none", label="near s = 0: s")
    right.plot([], [], "+", color="tab:red", ms=5, label=f"near s = L: L - s (L = {length:g})")
    reach = max((abs(s if s < 0.5 * length else length - s) for p in contact.points for pair in p.contact_stations
                 for s in pair), default=1.0)
    right.set_ylim(-0.03 * reach, 1.35 * reach)
    right.set_ylabel("distance along the crease from the strip's end [length]")
    right.set_title("contact region: crease stations of the rows in contact", fontsize=10)
    right.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    target.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(target, dpi=130, format="png")
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
