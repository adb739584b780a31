"""A finer mesh of a chain solved at one shortening, with the δ², δ³ terms of a coarser mesh (Section 3.2, eq:eP1).

On the meshes of one point, λ(δ) = P + αδ + βδ² + γδ³ + O(δ⁴) changes with the mesh mostly in P and α: the
part βh² + 2γh³ that P adds to λ(h) − hλ'(h) (``shortening_correction`` of
derivations/buckling_extrapolation.py, from a mesh's λ and λ' at h and h/2) converges much faster than the
load (measured on the half ellipses of aspects 0.55, 0.6, 1.5, 1.8 and 2, at the chains' shortenings: its change in
c is 3.9e-11 to 3.6e-8 from 8 to 16 intervals and 19-265 times less from 16 to 32, while the load itself changes by
up to 1.9e-3 from 8 to 16, on the symmetric 0.55). So a finer mesh is solved at h alone and borrows the
correction of the finest two-shortening mesh below it (``single_shortening_load``), when the correction's last
change is at most half the one before (the changes then sum to at most the last one on every finer mesh) and
its part of the bound is small; the bound takes that change into account, BORROW_FACTOR times.
"""
from __future__ import annotations

from dataclasses import dataclass

from symfold.generated import buckling_extrapolation as generated_extrapolation

#: the share of the tolerance the borrowed correction's part of the bound may take (else both shortenings)
BORROW_SHARE = 0.1
#: that part is BORROW_FACTOR × change: once for the value itself (|e_N − e_M| ≤ change when the correction's
#: changes at least halve with each doubling) and 1.25 × for the mesh difference the discretisation estimate
#: reads (its largest factor Fs/(2^p − 1), p ≥ 1)
BORROW_FACTOR = 2.25


@dataclass(frozen=True)
class BorrowedCorrection:
    """A coarser mesh's correction e_M = βh² + 2γh³ at the shortening h (λ units), its shortening bias (in c) and
    ``change`` = |e_M − e_M/2| (λ units), the correction's change over the last doubling."""

    shortening: float
    correction: float
    bias: float
    change: float

    def load(self, shortening: float, multiplier: float, slope: float, scale: float) -> tuple:
        """(c, its shortening part) of a mesh solved at h alone: c = scale (λ(h) − hλ'(h) + e_M) and the coarser
        mesh's bias plus BORROW_FACTOR × scale × change."""
        if shortening != self.shortening:
            raise ValueError(f"the correction was taken at the shortening {self.shortening!r}, not {shortening!r}")
        load = float(generated_extrapolation.single_shortening_load()(shortening, multiplier, slope, self.correction))
        return scale * load, float(self.bias + BORROW_FACTOR * scale * self.change)


def borrowed_correction(loads, scale: float, allowed: float) -> BorrowedCorrection | None:
    """The correction the next mesh borrows from ``loads`` (a point's meshes so far, coarse to fine: objects with
    ``intervals``, ``correction`` (None where not solved at two shortenings), ``shortening_bias`` and
    ``first.shortening``): that of the finest of its last three two-shortening meshes, when these double at one h,
    the correction's last change is at most half the one before, and BORROW_FACTOR × scale × that change is at most
    BORROW_SHARE × ``allowed`` (in c); else None (the next mesh is solved at both shortenings)."""
    two = [x for x in loads if x.correction is not None][-3:]
    if len(two) < 3:
        return None
    h = two[-1].first.shortening
    if any(x.first.shortening != h for x in two) or two[0].intervals * 2 != two[1].intervals \
            or two[1].intervals * 2 != two[2].intervals:
        return None
    before = abs(two[1].correction - two[0].correction)
    change = abs(two[2].correction - two[1].correction)
    if change > 0.5 * before or BORROW_FACTOR * scale * change > BORROW_SHARE * allowed:
        return None
    return BorrowedCorrection(shortening=h, correction=float(two[-1].correction),
                              bias=float(two[-1].shortening_bias), change=float(change))
