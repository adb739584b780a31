"""One module per ``symfold`` sub-command: argparse adapters over the library (no numerics here)."""
