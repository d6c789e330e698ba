"""``python -m steering_harness``: see :mod:`steering_harness.cli`."""

import sys

from .cli import main

sys.exit(main())
