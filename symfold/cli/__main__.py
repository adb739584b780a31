"""``python -m symfold.cli``: the same as the ``symfold`` command."""
import sys

from symfold.cli.main import main

sys.exit(main())
