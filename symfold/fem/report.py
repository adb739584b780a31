"""Plain-text reports of the shell results (the command line prints these)."""
from __future__ import annotations

KINDS = ("overlaid", "symmetric")


def buckling_text(r, check: dict | None = None, refined=None) -> str:
    """The modes of a FemBucklingResult, the half-mesh check and an optional mesh study."""
    lines = [(f"shell buckling, {r.elements} {r.mesh[0]} x {r.mesh[1]} per strip, theta = {r.arc_angle_deg:g} deg, "
             f"omega kg = {r.width / r.radius:.4g}, h = {r.thickness:.4g}, nu = {r.poisson:g}: {r.solver.status} "
             f"lowest factor, {r.solver.wall_time_s:.1f} s"),
             f"  {'mode':>4}  {'kind':<9} {'c (shell)':>10} {'c (reduced)':>11} {'P/(D omega)':>12}"]
    for m in r.modes:
        red = "" if m.reduced_load_coefficient is None else f"{m.reduced_load_coefficient:.6f}"
        lines.append(f"  {m.index:>4}  {m.kind:<9} {m.load_coefficient:>10.6f} {red:>11} {m.load_per_d_omega:>12.6g}")
    for kind, row in (check or {}).items():
        lines.append(f"  {kind}: c on the half mesh {tuple(row['mesh'])} = {row['half_mesh']:.6f}, difference "
                     f"{row['difference']:+.1e}")
    for kind in (KINDS if refined is not None else ()):
        order = refined.observed_order[kind]
        values = ", ".join(f"{v:.6f}" for v in refined.load_coefficients[kind])
        lines.append(f"  mesh study {kind} {refined.meshes}: {values}; observed order "
                     f"{'n/a' if order is None else f'{order:.2f}'}, "
                     f"error of the finest ~{refined.error_estimate[kind]:.1e}")
    return "\n".join(lines)


def path_text(r) -> str:
    """A FemPathResult: the run and c at the comparison shortenings beside `symfold path`."""
    lines = [(f"{r.mode} path, {r.elements} {r.mesh}, omega kg = {r.width / r.radius:.4g}, h = {r.thickness:.4g}: "
              f"{r.solver.extra['increments']} increments to dy kg = {r.shortening[-1]:.4g} in "
              f"{r.solver.wall_time_s:.1f} s; linear buckling c = {r.linear_buckling_load_coefficient:.5f}; "
              f"imperfection {r.imperfection:g} h" + (" and twice that, extrapolated to 0" if r.extrapolated else "")),
             f"  {'dy kg':>6} {'c (shell)':>10} {'c (symfold path)':>17}"]
    for row in r.comparison:
        red = "" if row["reduced"] is None else f"{row['reduced']:.5f}"
        lines.append(f"  {row['shortening']:>6.3g} {row['fem']:>10.5f} {red:>17}")
    if r.contact:
        lines.append(contact_text(r.contact))
    return "\n".join(lines)


def contact_text(contact: dict) -> str:
    """--check-contact: where the deformed strips first cross (symfold.fem.interpenetration), or that they do not."""
    rows = contact["increments"]
    separation = max(row["separation"] for row in rows)
    if not contact["found"]:
        return (f"  strips: no crossing at any of the {len(rows)} increments (each strip itself"
                + (", and the pair" if any(row["strips_cross_each_other"] is not None for row in rows) else
                   f"; the strips lie on each other, separation at most {separation:.2g}") + ")")
    low, high = contact["shortening_bracket"]
    return f"  strips: first crossing between dy kg = {low:.4g} and {high:.4g} ({', '.join(contact['crossed'])})"


def sweep_text(s) -> str:
    """A WidthSweep: c per width, the ω → 0 extrapolations and `symfold buckle`'s c."""
    kinds = tuple(s.load_coefficients)
    lines = [f"width study, theta = {s.arc_angle_deg:g} deg, {s.elements} {s.mesh}, h/omega = {s.thickness_ratio:.4g}",
             f"  {'omega kg':>9} " + " ".join(f"{k:>10}" for k in kinds)]
    for i, w in enumerate(s.widths):
        lines.append(f"  {w:>9.5f} " + " ".join(f"{s.load_coefficients[k][i]:>10.6f}" for k in kinds))
    for k in kinds:
        e, red = s.extrapolation[k], s.reduced.get(k)
        lines.append(f"  {k}: c(omega -> 0) = {e['value']:.5f} +- {e['error_estimate']:.1e}"
                     + ("" if red is None else f"; symfold buckle {red:.5f}, difference {s.difference[k]:+.1e} "
                        f"({agreement(s.difference[k], e['error_estimate'])})"))
    if any(e.get("error_method") for e in s.extrapolation.values()):
        lines.append(f"  (the bar: {next(iter(s.extrapolation.values()))['error_method']})")
    return "\n".join(lines)


def agreement(difference, bar) -> str:
    """Whether a difference lies inside an error bar, said plainly."""
    if difference is None or not bar:
        return "no bar"
    ratio = abs(difference) / bar
    return "within the bar" if ratio <= 1 else f"outside the bar: {ratio:.1f} times it"
