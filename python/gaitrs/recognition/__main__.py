"""``python -m gaitrs.recognition recognize …``: the command before it is wired into ``gaitrs``."""

import sys

from gaitrs.recognition.command import main

sys.exit(main())
