"""``python -m osmofilm``: the command line (same as the ``osmofilm`` command)."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
