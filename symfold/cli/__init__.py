"""The ``symfold`` command line: ``main`` and one argparse adapter per command in ``commands/``."""
from symfold.cli.main import main

__all__ = ["main"]
