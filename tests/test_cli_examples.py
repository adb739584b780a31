"""Every example command printed by a ``--help`` runs: each is read from the help texts, then run in this process
(``main(argv)``) in a temporary folder that sees the repository's examples/, and must exit 0."""
import argparse
import contextlib
import io
import re
import shlex
from pathlib import Path

import pytest

from symfold.cli.main import build_parser, main

ROOT = Path(__file__).resolve().parents[1]
#: the examples that take more than about 5 s each (measured in one run, two cores shared with other work: the
#: 80-step bistrip path 39 s, the bistrip general-force solve 14 s, the PDF pattern with glue tabs 13 s, each
#: design 9 s; the file 46 s of CPU in all); the others (the helical folds, two bistrip solves, three buckling
#: loads, a view) take 1 to 7 s each
SLOW = {"symfold bistrip --ends pinned --shortening 4 --path --steps 80 --plot path.png --json",
        "symfold bistrip --force 0.1,0.01,0 --torsion-ends same --length 15 --geodesic-curvatures 0.3,-0.3",
        "symfold fold examples/degenerate_arcs.toml --out folded/ --pdf --paper A4 --glue-tabs",
        "symfold design examples/design_target_arc.toml --out design/",
        "symfold design examples/design_shape.toml --out shape/"}


def _help_texts(parser=None, name="symfold"):
    """(command, its description and epilog) for the command line and every sub-command, nested ones too."""
    parser = parser or build_parser()
    yield name, "\n".join(text for text in (parser.description, parser.epilog) if text)
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub_name, sub in action.choices.items():
                yield from _help_texts(sub, f"{name} {sub_name}")


def help_examples(text: str) -> list[str]:
    """The example commands of a help text: the lines of a paragraph that begins ``Example:`` or ``Examples:``
    (the first one may follow the word on its line)."""
    found, in_examples = [], False
    for line in text.splitlines():
        stripped = line.strip()
        heading = re.match(r"Examples?:\s*(.*)", stripped)
        if heading:
            in_examples, stripped = True, heading.group(1)
        elif not stripped:
            in_examples = False
        if in_examples and stripped.startswith("symfold "):
            found.append(stripped)
    return found


EXAMPLES = [(name, example) for name, text in _help_texts() for example in help_examples(text)]


def test_the_examples_are_found():
    """The reader finds every command's examples (fold, design, bistrip, buckle and view print some), and only
    them."""
    by_command = {}
    for name, example in EXAMPLES:
        by_command.setdefault(name, []).append(example)
        assert example.split()[:2] == name.split()[:2], (name, example)
    assert {"symfold fold", "symfold design", "symfold bistrip", "symfold buckle", "symfold view"} <= set(by_command)
    assert len(by_command["symfold fold"]) == 4 and len(by_command["symfold bistrip"]) == 4
    assert help_examples("Examples: symfold a --x\n  symfold b\n\n  symfold c  not an example\nExample: symfold d") \
        == ["symfold a --x", "symfold b", "symfold d"]


@pytest.mark.parametrize("example", [pytest.param(example, id=example.removeprefix("symfold "),
                                                  marks=[pytest.mark.slow] if example in SLOW else [])
                                     for _, example in EXAMPLES])
def test_help_example_runs(example, tmp_path, monkeypatch):
    """The example exits 0 as printed (its files written into a temporary folder)."""
    if example.startswith("symfold view"):
        pytest.importorskip("plotly")  # the [view] extra
    (tmp_path / "examples").symlink_to(ROOT / "examples", target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(shlex.split(example)[1:])
    assert code == 0, f"{example} exited {code}:\n{err.getvalue()[-2000:]}\n{out.getvalue()[-2000:]}"
