"""Plain-text summaries of bistrip results and paths (what ``symfold bistrip`` prints without --json)."""
from __future__ import annotations

import numpy as np

from symfold.bistrip.accuracy import format_with_error


def _vector(values, error=None) -> str:
    return "(" + ", ".join(format_with_error(v, error, sign=True) for v in np.asarray(values, dtype=float)) + ")"


def _range(values, error) -> str:
    return "[" + ", ".join(format_with_error(v, error) for v in values) + "]"


def accuracy_line(result) -> str:
    """field_error beside the tolerance, and whether it is met (with the reason when not)."""
    accuracy = result.report.get("accuracy")
    bound = "not estimated" if result.field_error is None else f"{result.field_error:.2g}"
    if accuracy is None:
        return f"  field_error (bound on max|Δκ|, |Δτ|): {bound}"
    verdict = "met" if accuracy["met"] else f"NOT met: {accuracy['reason']}"
    return (f"  field_error (bound on max|Δκ|, |Δτ|): {bound}, tol {accuracy['tol']:g} {verdict} "
            f"({accuracy['intervals']} intervals)")


def result_lines(result, comparison: dict | None = None) -> list[str]:
    """The summary of one solution: load, solver, shape, end moments and force in the fixed frame, each
    value to the digits its bound supports (``field_error_detail["quantity_errors"]``)."""
    info, report, parameters = result.solver, result.report, result.parameters
    errors = dict(result.field_error_detail.get("quantity_errors", {}))
    field = result.field_error
    if result.ends == "paper":
        head = f"bistrip: N0 = {result.applied_force} (crease frame at s = 0), torsion ends {result.torsion_ends}"
    else:
        head = (f"bistrip: {result.ends} ends, {result.control} control: load P = {result.load:.6g}, "
                f"shortening d = {result.shortening:.6g}")
    lines = [f"{head}, length {parameters.length:.6g}, kg = {parameters.geodesic_curvatures}",
             f"  solver: {info.extra.get('method', '')}: {info.status}, {info.iterations} iterations, "
             f"{info.wall_time_s:.3f} s, {info.nodes} intervals"]
    for leg in info.extra.get("legs", []):
        lines.append(f"    leg {leg['from']} -> {leg['to']}: {leg['stop_reason']}, {leg['steps']} steps")
    lines.append(accuracy_line(result))
    for key in ("torsion_range", "torsion_changes_sign", "curvature_range", "projected_inflections"):
        if report.get(key) is not None:
            value = report[key]
            shown = _range(value, field) if key.endswith("_range") and field is not None else value
            lines.append(f"  {key}: {shown}")
    lines.append(f"  force_fixed (N in the fixed frame x = t(0), y = n(0), z = b(0)): "
                 f"{_vector(result.force_fixed, errors.get('force_fixed'))}")
    moment = errors.get("end_moments")
    lines.append(f"  end_moments (resultant M, fixed frame): s = 0: {_vector(result.end_moments[0], moment)}, "
                 f"s = L: {_vector(result.end_moments[1], moment)}")
    if result.ends == "paper":
        couples = report["implied_end_couples"]
        couple = errors.get("implied_end_couples")
        lines.append(f"  the paper's end conditions imply end couples: at s = 0 a twisting couple M3 = "
                     f"{format_with_error(couples['start_twisting_couple'], couple, sign=True)} about the tangent "
                     f"(M1 = M2 = 0 there), at s = L |M(L)| = "
                     f"{format_with_error(couples['end_moment_magnitude'], couple)} (M(L) = M(0) - (r(L) - r(0)) x N); "
                     "a pinned rig applies neither (use --ends pinned)")
    lines.append(f"  end_to_end: {_vector(result.end_to_end, errors.get('end_to_end'))}, end displacement "
                 f"{format_with_error(result.end_displacement, errors.get('end_displacement'), sign=True)}, "
                 f"stored energy {format_with_error(result.energy, errors.get('energy'))}")
    if "in_plane" in report:
        finite = report["in_plane"]
        difference = finite["difference_to_rigid"]
        lines.append(f"  in-plane stiffness EI_g = {finite['in_plane_stiffness']:.6g}: max |kappa - rigid| = "
                     f"{difference['curvature']:.3g}, max |tau - rigid| = {difference['torsion']:.3g}, max |m_i2 - "
                     f"rigid multiplier| = {difference['in_plane_moments']:.3g}")
    lines.extend(regular_lines(result.report))
    lines.append(f"  surfaces_intersect: {result.surfaces_intersect}" + (
        " (NOT admissible: the strips pass through each other)" if result.surfaces_intersect else " (admissible)"))
    if comparison is not None:
        lines.append(f"  scipy solve_bvp: max |dκ| = {comparison['max_curvature_difference']:.3g}, "
                     f"max |dτ| = {comparison['max_torsion_difference']:.3g}")
    return lines


def regular_lines(report: dict) -> list[str]:
    """The regular state's flags: strips whose normal curvature changes sign, flat crossings, blown-up multipliers."""
    lines = []
    flips = [str(i + 1) for i, flag in enumerate(report.get("normal_curvature_changes_sign") or []) if flag]
    if flips:
        strips = "strip " + flips[0] if len(flips) == 1 else "strips " + " and ".join(flips)
        lines.append(f"  normal curvature changes sign on {strips} (it bends the other way there)")
    for crossing in report.get("flat_crossings") or []:
        blow = ("the rigid model's multipliers m12, m22 blow up there (M1 != 0)" if crossing["multipliers_blow_up"]
                else "M1 = 0 there: the multipliers stay bounded")
        lines.append(f"  flat crossing (sin theta = 0) at s = {crossing['station']:.6g}, M1 = {crossing['M1']:+.3g}: "
                     f"{blow}")
    return lines


def path_lines(path) -> list[str]:
    """The summary of a force-displacement path."""
    load = "λ N0" if path.ends == "paper" else ("λ P" if path.control == "load" else "λ d")
    lines = [f"bistrip path: {path.ends} ends, load {load} for λ in [0, {path.max_load_factor:g}]: "
             f"{path.stop_reason}, {len(path.points)} points, {path.solver.wall_time_s:.2f} s",
             f"  start: {path.start.get('kind')} ({path.start.get('from', path.start.get('reason', ''))})"]
    for point in path.points[:: max(1, len(path.points) // 10)]:
        stable = "-" if point.stable is None else ("stable" if point.stable else f"unstable ({point.morse_index})")
        admissible = "" if point.admissible is None else (
            "" if point.admissible else "  NOT admissible (the strips pass through each other)")
        lines.append(f"    λ = {point.load_factor:8.4f}  load {point.load:+.6g}  displacement "
                     f"{point.end_displacement:+.6g}  energy {point.energy:.6g}  {stable}{admissible}")
    for special in path.special_points:
        lines.append(f"  {special['kind']} at λ = {special['load_factor']:.6g} (load {special['load']:+.6g})")
    lines.extend(contact_lines(path))
    if path.loading_unloading_difference is not None:
        lines.append(f"  loading and unloading agree to {path.loading_unloading_difference:.2g} (max |Δw|)")
    if path.direct_comparison.get("max_curvature_difference") is not None:
        lines.append(f"  path end against the direct solve: max |Δκ| = "
                     f"{path.direct_comparison['max_curvature_difference']:.2g}")
    if path.accuracy:
        accuracy = path.accuracy
        worst = "not estimated" if accuracy["worst_field_error"] is None else (
            f"{accuracy['worst_field_error']:.2g} (at λ = {accuracy['at_load_factor']:.4g})")
        verdict = "met at every point" if accuracy["met"] else f"NOT met: {accuracy['reason']}"
        refined = (f", {accuracy['refined_points']} point(s) refined, up to {accuracy['finest_intervals']} intervals"
                   if accuracy.get("refined_points") else "")
        lines.append(f"  field_error (bound on max|Δκ|, |Δτ|) worst {worst}, tol {accuracy['tol']:g} {verdict} "
                     f"({accuracy['intervals']} intervals{refined})")
    if path.stability_note:
        lines.append(f"  note: {path.stability_note}")
    return lines


def contact_lines(path) -> list[str]:
    """Where the strips of a path first touch (symfold.bistrip.contact), or that they never do."""
    first = path.first_contact
    if not first:
        return []
    if not first.get("found"):
        return [f"  contact: none, every point admissible (smallest gap {min(_gaps(path), default=float('nan')):.3g})"]
    bad = sum(1 for p in path.points if p.admissible is False)
    where = (f"load {first['load']:+.6g}, displacement {first['end_displacement']:+.6g}, gap {first['gap']:.2g} "
             f"({first['gap_pair']}: station s = {first['station']:.4g} against s = {first['other_station']:.4g})")
    bracket = (f", displacement bracket [{first['displacement_bracket'][0]:.6g}, "
               f"{first['displacement_bracket'][1]:.6g}] by bisection" if first.get("displacement_bracket") else "")
    return [f"  first contact at {where}{bracket}; {bad} of {len(path.points)} points NOT admissible (the strips "
            "pass through each other: not physical, no stability claimed)"]


def contact_path_lines(contact) -> list[str]:
    """The summary of a path continued with contact (symfold.bistrip.contact_nlp)."""
    lines = [f"with contact (non-penetration imposed) from shortening {contact.start_shortening:.6g}: "
             f"{len(contact.points)} points, {contact.stop_reason}"]
    for point in contact.points:
        lines.append(f"    d = {point.shortening:.5g}  load {point.load:+.6g}  contact force {point.contact_force:.3g} "
                     f"({point.active_pairs} pairs)  smallest gap {point.gap:.2g}  crosses: {point.crosses}")
    if contact.energy_check:
        lines.append(f"  load against dE/dd (differences): {contact.energy_check['max_relative_difference']:.2g} "
                     "(relative)")
    return lines


def _gaps(path):
    return [p.gap for p in path.points if p.gap is not None]


def branches_lines(found) -> list[str]:
    """The summary of ``bistrip_branches``: one line per distinct equilibrium, the default marked."""
    info = found.solver
    lines = [f"bistrip branches at {found.load}: {len(found.branches)} distinct equilibria "
             f"({info.extra['method']}; {info.extra['solves']} solves from {info.extra['starts']} starts, "
             f"{info.wall_time_s:.1f} s)",
             "  default (what symfold bistrip returns): "
             + (f"branch {found.default_index}, reached by the {found.default_route}"
                if found.default_index is not None else f"none ({found.default_route})")]
    for branch in found.branches:
        stability = "" if branch.stable is None else (
            f", {'stable' if branch.stable else 'unstable'} (Morse index {branch.morse_index})")
        lines.append(f"  [{branch.index}]{' *' if branch.default else ''} energy {branch.energy:.6g}, kappa in "
                     f"[{branch.curvature_range[0]:.4g}, {branch.curvature_range[1]:.4g}], tau in "
                     f"[{branch.torsion_range[0]:+.4g}, {branch.torsion_range[1]:+.4g}]{stability}; found from "
                     f"{branch.origin}")
        lines.append(f"      end moments M(0) = {_vector(branch.end_moments[0])}, "
                     f"M(L) = {_vector(branch.end_moments[1])}, field error {branch.field_error:.2g}")
    if found.rejected:
        lines.append(f"  {len(found.rejected)} converged point(s) not mesh-converged (not listed)")
    return lines
