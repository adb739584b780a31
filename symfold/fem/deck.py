"""CalculiX input decks: a small structured model, its writer and a parser of what the writer emits.

Only the keywords symfold needs (CalculiX 2.20 manual names): *NODE, *ELEMENT, *NSET, *EQUATION,
*MATERIAL/*ELASTIC, *SHELL SECTION, *BOUNDARY, *STEP (NLGEOM, INC), *BUCKLE, *STATIC, *CLOAD,
*NODE FILE, *NODE PRINT, *END STEP. Numbers are written with at most 13 significant digits: CalculiX
reads a field of at most 20 characters, and a longer one (e.g. cos(π/2) = 6.123233995736766e-17
printed in full) is silently truncated into a different number.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from symfold.errors import SpecError

DOF_NAMES = {1: "ux", 2: "uy", 3: "uz"}


@dataclass(frozen=True)
class ElementBlock:
    type: str
    elset: str
    ids: tuple
    connectivity: tuple  # tuple of tuples of node ids


@dataclass(frozen=True)
class Boundary:
    """An SPC: node (or node set) ``target``, degrees of freedom first..last, prescribed value."""

    target: str
    first: int
    last: int
    value: float = 0.0


@dataclass(frozen=True)
class Output:
    """*NODE FILE / *NODE PRINT request: the keyword line's parameters and the variables."""

    keyword: str  # "NODE FILE" or "NODE PRINT"
    parameters: tuple  # e.g. (("OUTPUT", "2D"),) or (("NSET", "LOADEND"), ("TOTALS", "ONLY"))
    variables: tuple  # e.g. ("U",) or ("U", "RF")


@dataclass(frozen=True)
class Step:
    """One analysis step: *BUCKLE (modes, accuracy) or *STATIC (increment control), loads, outputs."""

    procedure: str  # "BUCKLE" or "STATIC"
    data: tuple  # the procedure's data line
    nlgeom: bool = False
    max_increments: int | None = None
    boundaries: tuple = ()
    cloads: tuple = ()  # (node, dof, value)
    outputs: tuple = ()


@dataclass(frozen=True)
class Deck:
    """A shell model: nodes, elements, sets, linear equations, one material, sections, SPCs, steps."""

    heading: str
    node_ids: np.ndarray
    xyz: np.ndarray
    blocks: tuple
    node_sets: dict
    equations: tuple  # each a tuple of (node, dof, coefficient); the first term is the dependent one
    material: tuple  # (name, youngs, poisson)
    sections: tuple  # (elset, material name, thickness)
    boundaries: tuple
    steps: tuple
    extra: dict = field(default_factory=dict, compare=False)

    def node_coordinates(self) -> dict:
        return {int(n): self.xyz[k] for k, n in enumerate(self.node_ids)}


def number(value: float) -> str:
    """A float as CalculiX reads it back: at most 13 significant digits (≤ 20 characters)."""
    value = float(value)
    if not math.isfinite(value):
        raise SpecError("deck", f"non-finite number {value!r} in the CalculiX deck")
    if value == 0.0:
        return "0"
    return f"{value:.13g}"


def _snap(xyz: np.ndarray) -> np.ndarray:
    """Coordinates within 1e-13 of the model's size from zero are written as exact zeros."""
    scale = float(np.max(np.abs(xyz))) if xyz.size else 1.0
    out = np.array(xyz, dtype=float)
    out[np.abs(out) < 1e-13 * max(scale, 1e-300)] = 0.0
    return out


def _id_lines(ids, per_line: int = 16):
    ids = [str(int(i)) for i in ids]
    return [", ".join(ids[k:k + per_line]) for k in range(0, len(ids), per_line)]


def _parameters(pairs) -> str:
    return "".join(f", {k}={v}" if v is not None else f", {k}" for k, v in pairs)


def write_deck(deck: Deck) -> str:
    """The deck as CalculiX input text."""
    lines = ["*HEADING", deck.heading, "*NODE, NSET=NALL"]
    for n, (x, y, z) in zip(deck.node_ids, _snap(deck.xyz)):
        lines.append(f"{int(n)}, {number(x)}, {number(y)}, {number(z)}")
    for block in deck.blocks:
        lines.append(f"*ELEMENT, TYPE={block.type}, ELSET={block.elset}")
        for eid, nodes in zip(block.ids, block.connectivity):
            lines.append(", ".join(str(int(v)) for v in (eid, *nodes)))
    for name, ids in deck.node_sets.items():
        lines.append(f"*NSET, NSET={name}")
        lines.extend(_id_lines(ids))
    if deck.equations:
        lines.append("*EQUATION")
        for terms in deck.equations:
            lines.append(str(len(terms)))
            flat = [f"{int(n)}, {int(d)}, {number(c)}" for n, d, c in terms]
            for k in range(0, len(flat), 4):
                lines.append(", ".join(flat[k:k + 4]))
    name, youngs, poisson = deck.material
    lines += [f"*MATERIAL, NAME={name}", "*ELASTIC", f"{number(youngs)}, {number(poisson)}"]
    for elset, material, thickness in deck.sections:
        lines += [f"*SHELL SECTION, ELSET={elset}, MATERIAL={material}", number(thickness)]
    lines.extend(_boundary_lines(deck.boundaries))
    for step in deck.steps:
        head = "*STEP" + (", NLGEOM" if step.nlgeom else "")
        if step.max_increments is not None:
            head += f", INC={int(step.max_increments)}"
        lines += [head, f"*{step.procedure}", ", ".join(number(v) if isinstance(v, float) else str(v)
                                                         for v in step.data)]
        lines.extend(_boundary_lines(step.boundaries))
        if step.cloads:
            lines.append("*CLOAD")
            lines.extend(f"{int(n)}, {int(d)}, {number(v)}" for n, d, v in step.cloads)
        for out in step.outputs:
            lines += [f"*{out.keyword}{_parameters(out.parameters)}", ", ".join(out.variables)]
        lines.append("*END STEP")
    return "\n".join(lines) + "\n"


def _boundary_lines(boundaries):
    if not boundaries:
        return []
    lines = ["*BOUNDARY"]
    for b in boundaries:
        text = f"{b.target}, {b.first}, {b.last}"
        if b.value != 0.0:
            text += f", {number(b.value)}"
        lines.append(text)
    return lines


# ---------------------------------------------------------------------------------------------- parser
def _keyword(line: str):
    parts = [p.strip() for p in line[1:].split(",")]
    params = {}
    for p in parts[1:]:
        if "=" in p:
            k, v = p.split("=", 1)
            params[k.strip().upper()] = v.strip()
        elif p:
            params[p.upper()] = None
    return parts[0].upper(), params


def _fields(line: str):
    return [f.strip() for f in line.split(",") if f.strip() != ""]


def parse_deck(text: str) -> Deck:
    """Read back a deck written by :func:`write_deck` (the keywords above only)."""
    lines = [ln.rstrip() for ln in text.splitlines() if ln.strip() and not ln.startswith("**")]
    heading, nodes, blocks, sets, equations = "", [], [], {}, []
    material, sections, boundaries, steps = None, [], [], []
    step = None
    i = 0

    def data_lines():
        nonlocal i
        out = []
        while i < len(lines) and not lines[i].startswith("*"):
            out.append(lines[i])
            i += 1
        return out

    while i < len(lines):
        key, params = _keyword(lines[i])
        i += 1
        body = data_lines()
        if key == "HEADING":
            heading = body[0] if body else ""
        elif key == "NODE":
            nodes += [(int(f[0]), *map(float, f[1:4])) for f in map(_fields, body)]
        elif key == "ELEMENT":
            rows = [list(map(int, _fields(b))) for b in body]
            blocks.append(ElementBlock(type=params["TYPE"], elset=params["ELSET"], ids=tuple(r[0] for r in rows),
                                       connectivity=tuple(tuple(r[1:]) for r in rows)))
        elif key == "NSET":
            sets[params["NSET"]] = np.array([int(v) for b in body for v in _fields(b)], dtype=int)
        elif key == "EQUATION":
            k = 0
            while k < len(body):
                count = int(_fields(body[k])[0])
                k += 1
                values = []
                while len(values) < 3 * count:
                    values += _fields(body[k])
                    k += 1
                equations.append(tuple((int(values[3 * t]), int(values[3 * t + 1]), float(values[3 * t + 2]))
                                       for t in range(count)))
        elif key == "MATERIAL":
            material = [params["NAME"]]
        elif key == "ELASTIC":
            material += [float(v) for v in _fields(body[0])[:2]]
        elif key == "SHELL SECTION":
            sections.append((params["ELSET"], params["MATERIAL"], float(_fields(body[0])[0])))
        elif key == "BOUNDARY":
            parsed = []
            for b in body:
                f = _fields(b)
                parsed.append(Boundary(target=f[0], first=int(f[1]), last=int(f[2]) if len(f) > 2 else int(f[1]),
                                       value=float(f[3]) if len(f) > 3 else 0.0))
            if step is None:
                boundaries += parsed
            else:
                step["boundaries"] += parsed
        elif key == "STEP":
            step = {"nlgeom": "NLGEOM" in params, "max_increments": int(params["INC"]) if "INC" in params else None,
                    "boundaries": [], "cloads": [], "outputs": []}
        elif key in ("BUCKLE", "STATIC"):
            step["procedure"] = key
            step["data"] = tuple(_number_or_int(v) for v in _fields(body[0])) if body else ()
        elif key == "CLOAD":
            step["cloads"] += [(int(f[0]), int(f[1]), float(f[2])) for f in map(_fields, body)]
        elif key in ("NODE FILE", "NODE PRINT"):
            step["outputs"].append(Output(keyword=key, parameters=tuple(params.items()),
                                          variables=tuple(v for b in body for v in _fields(b))))
        elif key == "END STEP":
            steps.append(Step(procedure=step["procedure"], data=step["data"], nlgeom=step["nlgeom"],
                              max_increments=step["max_increments"], boundaries=tuple(step["boundaries"]),
                              cloads=tuple(step["cloads"]), outputs=tuple(step["outputs"])))
            step = None
        else:
            raise SpecError("deck", f"keyword *{key} is not one symfold writes")
    node_array = np.array(nodes, dtype=float).reshape(-1, 4)
    return Deck(heading=heading, node_ids=node_array[:, 0].astype(int), xyz=node_array[:, 1:], blocks=tuple(blocks),
                node_sets=sets, equations=tuple(equations), material=tuple(material or ()),
                sections=tuple(sections), boundaries=tuple(boundaries), steps=tuple(steps))


def _number_or_int(text: str):
    try:
        return int(text)
    except ValueError:
        return float(text)
