import sys

from shapeshaper.cli import main

sys.exit(main())
