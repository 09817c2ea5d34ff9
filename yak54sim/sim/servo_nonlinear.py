"""The servo command path's two flight-only nonlinearities, in front of the JSBSim servo model
(``aircraft/yak54/systems/hs5645mg.xml``): the flight computer's PWM resolution and the
play (backlash) of the servo's gear train and linkage.

* **Resolution** (``plant.servo_resolution_deg``): the flight computer writes each surface
  command as a PWM pulse width, and the pulse width has a finite step. Table A.2 maps
  1.0-2.0 ms onto -50..+50 deg (0.1 deg per microsecond), so a timer of 1 us resolution moves a
  surface in steps of 0.1 deg. The command is rounded to the nearest multiple of the step,
  ``u_q = step round(u / step)``; the throttle channel in the same steps of its servo angle
  (100 deg for throttle 0..1).
* **Backlash** (``plant.servo_backlash_deg``): the play operator of width ``w`` on each
  surface command, ``y = u - w/2`` when ``u > y + w/2``, ``y = u + w/2`` when ``u < y - w/2``,
  else ``y`` unchanged; it starts at the first command (no offset at the trim). The play sits
  between the servo's output and the surface; here it acts on the command, in front of the
  servo's dead zone and its second-order response (A.1): for the slow aileron motions of path
  following the two orders give the same surface position once the servo has settled.

Both act only in flight (:meth:`yak54sim.sim.plant.Plant.set_controls`): the trim is solved on
the servo model alone (its dead zone is invertible, a rounding and a play are not), so the
trimmed start holds its surfaces exactly and the first commands of the flight carry the
nonlinearities. This module never imports jsbsim.
"""

from __future__ import annotations

import math


class ServoCommandShaper:
    """Resolution (``step_rad``, 0: none) and backlash (``backlash_rad``, the play's full width,
    0: none) on the four servo commands (aileron, elevator, rudder in rad; throttle 0..1, whose
    servo spans ``throttle_span_rad``: the airframe's, ``Airframe.throttle_span_rad``)."""

    def __init__(self, step_rad: float, backlash_rad: float, throttle_span_rad: float) -> None:
        if not (math.isfinite(step_rad) and step_rad >= 0.0):
            raise ValueError(f"servo resolution {step_rad!r} rad: must be >= 0")
        if not (math.isfinite(backlash_rad) and backlash_rad >= 0.0):
            raise ValueError(f"servo backlash {backlash_rad!r} rad: must be >= 0")
        self.step_rad = float(step_rad)
        self.half_play_rad = 0.5 * float(backlash_rad)
        if not (math.isfinite(throttle_span_rad) and throttle_span_rad > 0.0):
            raise ValueError(f"throttle servo span {throttle_span_rad!r} rad: must be > 0")
        self._throttle_step = self.step_rad / float(throttle_span_rad)
        self._held: tuple[float, float, float] | None = None
        """The play operator's outputs (aileron, elevator, rudder); None before the first
        command."""

    def reset(self) -> None:
        """Forget the play's state (the next command starts it)."""
        self._held = None

    def shape(
        self, aileron_rad: float, elevator_rad: float, rudder_rad: float, throttle: float
    ) -> tuple[float, float, float, float]:
        """The commands the servos receive: rounded to the resolution, then through the play
        (surfaces only). Called at every loop step of a flight (the default plant has a
        resolution): the channels are written out, with no list or helper call per value."""
        step = self.step_rad
        if step > 0.0:  # u_q = step round(u / step)
            a = step * round(aileron_rad / step)
            e = step * round(elevator_rad / step)
            r = step * round(rudder_rad / step)
            t_step = self._throttle_step  # (0.0 only for a step below about 1e-308 rad)
            t = throttle - 0.5
            thr = (t_step * round(t / t_step) if t_step > 0.0 else t) + 0.5
        else:
            a, e, r, thr = aileron_rad, elevator_rad, rudder_rad, throttle
        half = self.half_play_rad
        if half > 0.0:
            held = self._held
            if held is not None:  # the play: the output moves only when u leaves y -+ w/2
                ya, ye, yr = held
                a = a - half if a > ya + half else a + half if a < ya - half else ya
                e = e - half if e > ye + half else e + half if e < ye - half else ye
                r = r - half if r > yr + half else r + half if r < yr - half else yr
            self._held = (a, e, r)
        return a, e, r, thr
