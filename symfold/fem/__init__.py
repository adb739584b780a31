"""Shell finite elements (CalculiX) beside the reduced models: buckling, width study, nonlinear paths.

The degenerate origami of Sec. 2.4 (two coincident annular strips hinged along the crease arc) is
meshed with shells, written as a CalculiX deck, run by ``ccx`` and compared with ``symfold buckle``
and ``symfold path`` (Sec. 3.2, Fig. 5). See docs/fem.md.

    symfold.fem.buckle(180.0, width=1/3)          -> FemBucklingResult (modes, kinds, c, reduced c)
    symfold.fem.width_sweep()                     -> WidthSweep (c against ω κg, ω → 0 extrapolation)
    symfold.fem.mesh_convergence(1/3)             -> MeshStudy
    symfold.fem.trace_path("overlaid")            -> FemPathResult (nonlinear c(δy) beside symfold path)
    symfold.fem.plate_buckling()                  -> PlateResult (closed-form check of the pipeline)
"""
from symfold.fem.buckling import FemBucklingResult, FemMode, bending_stiffness, buckle
from symfold.fem.curve import CreaseArc, load_curve
from symfold.fem.path import FemPathResult, trace_path
from symfold.fem.plate import PlateResult, plate_buckling
from symfold.fem.run import find_ccx
from symfold.fem.study import MeshStudy, WidthSweep, mesh_convergence, width_sweep

__all__ = ["CreaseArc", "FemBucklingResult", "FemMode", "FemPathResult", "MeshStudy", "PlateResult", "WidthSweep",
           "bending_stiffness", "buckle", "find_ccx", "load_curve", "mesh_convergence", "plate_buckling", "trace_path",
           "width_sweep"]
