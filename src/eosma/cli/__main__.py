"""``python -m eosma.cli``: the ``eosma`` command."""

import sys

from eosma.cli import main

sys.exit(main())
