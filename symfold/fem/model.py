"""The CalculiX model of the degenerate origami under an end load along the chord (Sec. 3.2, Fig. 5a).

* Hinge: the crease nodes are doubled and strip B's crease translations are tied to strip A's
  (*EQUATION u_B − u_A = 0, B dependent); rotations stay free, so the strips can fold about the crease.
* Supports on strip A's crease nodes (B follows through the hinge): the first end fixed (u = 0), the
  second sliding along the chord (u_y = u_z = 0), both free to rotate; the apex u_z = 0 removes the
  rigid rotation about the chord (exact: the loads and reactions lie on that axis, so the rotation
  costs no energy and the load does no work in it).
* Load: a compressive force along the chord at the sliding end (*BUCKLE), or a prescribed end
  shortening there (*STATIC, NLGEOM) with the reaction summed over both strips' end nodes.
* ``constraint`` (paths only): ``overlaid`` ties u_B = u_A at every node, ``symmetric`` ties
  u_B = M u_A (mirror across the sheet's plane) and keeps the crease in that plane, so the shell
  stays in the mode's own configuration space, as the reduced model does.
"""
from __future__ import annotations

import numpy as np

from symfold.fem.deck import Boundary, Deck, ElementBlock, Output, Step
from symfold.fem.mesh import OrigamiMesh

MATERIAL = "SHEET"
CONSTRAINTS = (None, "overlaid", "symmetric")


def _base(mesh: OrigamiMesh, xyz, thickness, youngs, poisson, constraint):
    n = mesh.strip_nodes
    ids = np.arange(1, 2 * n + 1)
    blocks = (ElementBlock(mesh.element_type, "STRIPA", tuple(range(1, len(mesh.elements_a) + 1)),
                           tuple(map(tuple, mesh.elements_a))),
              ElementBlock(mesh.element_type, "STRIPB",
                           tuple(range(len(mesh.elements_a) + 1, 2 * len(mesh.elements_a) + 1)),
                           tuple(map(tuple, mesh.elements_b))))
    equations = []
    for a, b in zip(mesh.crease_a, mesh.crease_b):
        equations += [((int(b), d, 1.0), (int(a), d, -1.0)) for d in (1, 2, 3)]
    spc = {(mesh.fixed_end, 1), (mesh.fixed_end, 2), (mesh.fixed_end, 3), (mesh.sliding_end, 2),
           (mesh.sliding_end, 3), (mesh.apex, 3)}
    if constraint is not None:
        crease = {int(k) for k in mesh.crease_a}
        sign_z = 1.0 if constraint == "overlaid" else -1.0
        for a in range(1, n + 1):
            if a in crease:
                if constraint == "symmetric":
                    spc.add((a, 3))
                continue
            for d in (1, 2, 3):
                equations.append(((a + n, d, 1.0), (a, d, -(sign_z if d == 3 else 1.0))))
    boundaries = tuple(Boundary(str(node), dof, dof) for node, dof in sorted(spc))
    sets = {"CREASEA": mesh.crease_a, "CREASEB": mesh.crease_b,
            "LOADEND": np.array([mesh.sliding_end, int(mesh.crease_b[-1])]),
            "FIXEDEND": np.array([mesh.fixed_end, int(mesh.crease_b[0])])}
    return {"node_ids": ids, "xyz": np.asarray(xyz, dtype=float), "blocks": blocks, "node_sets": sets,
            "equations": tuple(equations), "material": (MATERIAL, float(youngs), float(poisson)),
            "sections": (("STRIPA", MATERIAL, float(thickness)), ("STRIPB", MATERIAL, float(thickness))),
            "boundaries": boundaries}


def buckling_deck(mesh: OrigamiMesh, thickness: float, youngs: float, poisson: float, reference_load: float,
                  modes: int, accuracy: float = 1e-7) -> Deck:
    """Linear buckling (*BUCKLE) under a compressive ``reference_load`` along the chord."""
    base = _base(mesh, mesh.xyz, thickness, youngs, poisson, None)
    step = Step(procedure="BUCKLE", data=(int(modes), float(accuracy)),
                cloads=((mesh.sliding_end, 1, -float(reference_load)),),
                outputs=(Output("NODE FILE", (("OUTPUT", "2D"),), ("U",)),))
    heading = (f"symfold degenerate origami: R={mesh.radius:g} theta={mesh.arc_angle_deg:g}deg "
               f"width={mesh.width:g} {mesh.element_type} {mesh.across}x{mesh.along}")
    return Deck(heading=heading, steps=(step,), **base)


def path_deck(mesh: OrigamiMesh, xyz, thickness: float, youngs: float, poisson: float, shortening: float,
              initial_increment: float, max_increment: float, constraint=None, max_increments: int = 2000,
              field_output: bool = False) -> Deck:
    """Geometrically nonlinear (*STATIC, NLGEOM) end shortening of the (imperfect) origami ``xyz``.

    The sliding end is moved towards the fixed end by ``shortening``; increments are fractions of the
    step (time 0 to 1), automatic between 1e-6 and ``max_increment``. ``field_output``: every node's
    displacement at every increment in the .frd file too (for the strips' crossings).
    """
    base = _base(mesh, xyz, thickness, youngs, poisson, constraint)
    step = Step(procedure="STATIC", data=(float(initial_increment), 1.0, 1e-6, float(max_increment)), nlgeom=True,
                max_increments=int(max_increments),
                boundaries=(Boundary(str(mesh.sliding_end), 1, 1, -float(shortening)),),
                outputs=(Output("NODE PRINT", (("NSET", "LOADEND"), ("TOTALS", "ONLY")), ("RF",)),
                         Output("NODE PRINT", (("NSET", "LOADEND"),), ("U",)),
                         Output("NODE PRINT", (("NSET", "CREASEA"),), ("U",)))
                + ((Output("NODE FILE", (("OUTPUT", "2D"),), ("U",)),) if field_output else ()))
    heading = (f"symfold degenerate origami path: R={mesh.radius:g} theta={mesh.arc_angle_deg:g}deg "
               f"width={mesh.width:g} {mesh.element_type} {mesh.across}x{mesh.along}")
    return Deck(heading=heading, steps=(step,), **base)
