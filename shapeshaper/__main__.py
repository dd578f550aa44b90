import sys

from shapeshaper.cli import entry

sys.exit(entry())
