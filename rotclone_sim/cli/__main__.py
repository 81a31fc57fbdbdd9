"""``python -m rotclone_sim.cli``: the ``rotclone`` command."""

import sys

from rotclone_sim.cli.main import main

sys.exit(main())
