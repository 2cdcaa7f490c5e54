"""``python -m mooring_ros.cli``: the ``mooring_ros`` command."""
import sys

from . import main

sys.exit(main())
