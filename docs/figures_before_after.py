"""Before/after pictures of the figures issue 31 changed (docs/figures.md, "Before and after (issue 31)").

Reads each figure as it was at the revision before the change (git) and as it is now (docs/figures/), and writes
the two side by side, scaled to one height, into docs/figures/before_after/. Run from the repository's top:
``python docs/figures_before_after.py [REVISION]`` (default: the last revision before issue 31's figures).
"""
import io
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

BEFORE = "d96c66f"
FIGURES = ("bistrip_force_displacement", "bistrip_modes", "load_shortening", "load_vs_arc_angle", "width_sweep")


def side_by_side(name: str, revision: str, out: Path) -> Path:
    old = plt.imread(io.BytesIO(subprocess.run(["git", "show", f"{revision}:docs/figures/{name}.png"],
                                               capture_output=True, check=True).stdout))
    new = plt.imread(f"docs/figures/{name}.png")
    figure, axes = plt.subplots(1, 2, figsize=(12, 12 * max(old.shape[0] / old.shape[1],
                                                               new.shape[0] / new.shape[1]) / 2 + 0.4))
    for ax, image, title in zip(axes, (old, new), ("before", "after")):
        ax.imshow(image)
        ax.set_title(f"{name}.png: {title}", fontsize=11)
        ax.axis("off")
    figure.tight_layout()
    path = out / f"{name}.png"
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


if __name__ == "__main__":
    revision = sys.argv[1] if len(sys.argv) > 1 else BEFORE
    out = Path("docs/figures/before_after")
    out.mkdir(parents=True, exist_ok=True)
    for name in FIGURES:
        print(side_by_side(name, revision, out))
