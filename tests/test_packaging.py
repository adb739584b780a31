"""The wheel ships every package: pyproject.toml's explicit package list covers each folder of symfold/."""
import sys
from pathlib import Path

import symfold

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

ROOT = Path(symfold.__file__).resolve().parents[1]


def test_every_package_folder_is_listed_in_pyproject():
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    folders = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "symfold").rglob("__init__.py")}
    assert folders - listed == set(), f"packages missing from pyproject.toml: {sorted(folders - listed)}"
    assert {"symfold.generated", "symfold.derivations"} <= listed
