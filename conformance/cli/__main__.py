"""``python -m conformance.cli``: the command line."""
import sys

from conformance.cli import main

sys.exit(main())
