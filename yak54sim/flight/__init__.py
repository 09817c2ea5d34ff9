"""Flight logs: the documented flight-log format, importers for PX4 ULog, ArduPilot DataFlash and
MAVLink telemetry logs, steady-wind estimation from ground speed versus course, the
flight-vs-simulation comparison (closed loop and open-loop replay) and the flight-conditioned
Monte Carlo.

Modules (each holds one thing):

* :mod:`yak54sim.flight.format`: the column table (required / optional) and the sidecar schema;
  generates ``docs/flight-log-format.md``.
* :mod:`yak54sim.flight.reader`: reading a log with its checks (:func:`read_flight_log`).
* :mod:`yak54sim.flight.resample`: latest-sample resampling onto a uniform grid (importers).
* :mod:`yak54sim.flight.geo`: latitude/longitude to north/east of an origin.
* :mod:`yak54sim.flight.attitude`: quaternion to roll/pitch/yaw.
* :mod:`yak54sim.flight.imported`: what the importers share (the result record, the error,
  the range checks, the channel readers' :class:`~yak54sim.flight.imported.Build` and
  :class:`~yak54sim.flight.imported.Channel`).
* :mod:`yak54sim.flight.bounded`: every log reader bounded (a time budget, a progress guard,
  the reader's printing caught).
* :mod:`yak54sim.flight.ulog`, :mod:`yak54sim.flight.dataflash` and :mod:`yak54sim.flight.tlog`:
  the importers, each a tuple of channel readers; :mod:`yak54sim.flight.importing`:
  :func:`import_log`, which picks one by file content.
* :mod:`yak54sim.flight.gps_noise`: the GPS's fix-to-fix residual across the track in flight,
  which bounds the receiver's white noise (the import's summary).
* :mod:`yak54sim.flight.wind`: steady wind from ground speed versus course, or the wind triangle.
* :mod:`yak54sim.flight.align` and :mod:`yak54sim.flight.differences`: aligning two logs and their
  per-segment differences.
* :mod:`yak54sim.flight.replay`: the scenario built from a flight, the closed-loop run and the
  open-loop replay of the logged commands.
* :mod:`yak54sim.flight.report`: ``report.md`` / ``report.html`` of a comparison.
* :mod:`yak54sim.flight.envelope`: the flight-conditioned Monte Carlo (a sweep around the
  flight, flown by the run pool).
* :mod:`yak54sim.flight.wind_study`: the wind-estimation study (a sweep of simulated loiter
  logs, ``yak54sim wind-study``).
* :mod:`yak54sim.flight.cli`: the subcommands ``import-log``, ``estimate-wind``,
  ``compare-flight``.
"""
