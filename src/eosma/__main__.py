"""``python -m eosma``: the ``eosma`` command (the same :func:`eosma.cli.main`)."""

import sys

from eosma.cli import main

if __name__ == "__main__":
    sys.exit(main())
