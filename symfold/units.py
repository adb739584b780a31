"""Length units of the specs and exports: millimetres per unit (the SVG cutting pattern is at true scale in mm)."""

LENGTH_UNITS_MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}

#: The units FOLD files can name in ``frame_unit``.
FOLD_UNITS = ("mm", "cm", "m", "in")
