"""``python -m ttb``: the command line (:mod:`ttb.cli`)."""

import sys

from ttb.cli import main

if __name__ == "__main__":
    sys.exit(main())
