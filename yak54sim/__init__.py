"""The jobs users come for, on top of the simulator: the ``yak54sim`` command line (one front
door with a subcommand per job) and the job packages behind it.

Layer: this package may import every other package of the project; nothing below imports it.
"""
