"""``python -m privnav.cli``: the ``privnav`` command."""

import sys

from privnav.cli import main

sys.exit(main())
