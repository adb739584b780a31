"""CasADi functions emitted from derivations/ by `symfold regenerate` — do not edit.

Each module here is generated from the derivation of the same name; MANIFEST.json records the
derivation hashes, tool versions, signatures and operation counts.
"""
