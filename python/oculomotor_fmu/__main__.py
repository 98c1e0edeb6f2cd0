"""``python -m oculomotor_fmu``: the console script."""

import sys

from .cli import main

sys.exit(main())
