"""`python -m rtgel <command> ...`: see rtgel.cli."""

import sys

from rtgel.cli import main

sys.exit(main())
