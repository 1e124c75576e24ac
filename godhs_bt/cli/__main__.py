"""``python -m godhs_bt.cli``: the same command line as ``godhs-bt``."""

import sys

from godhs_bt.cli import main

sys.exit(main())
