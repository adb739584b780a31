"""Sub-commands of the ``symfold`` CLI, discovered by :mod:`symfold.cli`."""
