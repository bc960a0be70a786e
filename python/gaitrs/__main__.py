"""``python -m gaitrs``: the ``gaitrs`` command."""

import sys

from gaitrs.cli import main

sys.exit(main())
