"""``python -m mazeplan.cli``."""

import sys

from mazeplan.cli import main

sys.exit(main())
