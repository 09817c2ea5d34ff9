"""``python -m yak54sim``: the same front door as the ``yak54sim`` command."""

from yak54sim.cli import main

raise SystemExit(main())
