"""Imported first by every pool worker of the reproduction (``map_runs(preload=...)``): registers
the user laws its scenarios name (the roll-step stand-in, :mod:`yak54sim.reproduce.rollstep`)."""

from yak54sim.reproduce import rollstep

rollstep.ensure_registered()
