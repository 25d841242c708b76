"""``python -m slipkit.cli``: the same as the ``slipkit`` command."""

import sys

from slipkit.cli import main

sys.exit(main())
