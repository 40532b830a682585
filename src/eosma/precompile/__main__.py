"""``python -m eosma.precompile …`` (see :func:`eosma.precompile.main`)."""

import sys

from eosma.precompile import main

sys.exit(main())
