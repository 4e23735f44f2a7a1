"""``python -m rotor_rig`` = the ``rotor-rig`` command line."""

import sys

from .cli import main

sys.exit(main())
