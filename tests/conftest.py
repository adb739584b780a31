"""Test-session settings: the NLP cache (symfold.cache) lives in a temporary folder, not the user's (one per
xdist worker, as each imports this file), and ``pytest`` runs on every core.

With pytest-xdist installed (the test extra), a plain ``pytest`` distributes the tests over one worker per
core (``-n auto``) in ``--dist loadgroup`` mode, so tests marked ``xdist_group`` run one after another on one
worker: CalculiX runs (each would take the other core) and forked children. ``-n 0``, ``-n N`` or
``-p no:xdist`` choose otherwise.
"""
import os
import tempfile

import pytest

os.environ["SYMFOLD_CACHE_DIR"] = tempfile.mkdtemp(prefix="symfold-test-cache-")
os.environ.pop("SYMFOLD_CACHE_COMPILE", None)


@pytest.hookimpl(tryfirst=True)
def pytest_cmdline_main(config):
    """Every core by default: ``-n auto --dist loadgroup`` unless the command line says otherwise (this hook
    runs before xdist's own, which resolves ``auto``)."""
    if not config.pluginmanager.hasplugin("xdist") or os.environ.get("PYTEST_XDIST_WORKER"):
        return
    if config.getoption("numprocesses", None) is None and not config.getoption("usepdb", False):
        config.option.numprocesses = "auto"
        if config.getoption("dist", "no") == "no":
            config.option.dist = "loadgroup"
