"""`python -m formflight` runs the command line."""

import sys

from formflight.cli.main import entry_point

sys.exit(entry_point())
