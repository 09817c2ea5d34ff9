"""Sweep plugin for the tests: importing it registers the fault-injection laws of
``sweep_faults`` (what a worker's preload does with a user law module)."""

from sweep_faults import register

register()
