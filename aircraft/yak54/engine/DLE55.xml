<?xml version="1.0"?>
<!--
  DLE-55 (55 cc single-cylinder two-stroke gasoline engine, about 5.5 hp = 4.1 kW near 8500 rpm;
  commonly quoted figures, see aircraft/yak54/README.md).

  Represented with JSBSim's electric engine: shaft power = 4101 W x fcs/throttle-pos-norm. The
  system "dle55-power" in yak54.xml sets fcs/throttle-pos-norm to the engine's power fraction
  h(throttle) x g(rpm): the full-throttle power curve g(rpm) of a two-stroke (peak 1.0 at
  8500 rpm) times the carburettor curve h(throttle) = 0.03 + 0.97 throttle. The throttle lever
  position after its servo is fcs/throttle-servo-pos-norm.

  Why not the piston model: with JSBSim 1.3.3 its steady-state routine (used by trim and by
  propulsion/set-running) converged to false steady states for this engine (the same rpm and
  manifold pressure for every throttle, JSBSim issue #1440), and its friction and pumping terms,
  calibrated for four-stroke aircraft engines, gave negative shaft power below about 40 %
  throttle at 33 m/s, so trim failed ("udot doesn't appear to be trimmable").
-->
<electric_engine name="DLE-55">
  <power unit="WATTS"> 4101.0 </power>
</electric_engine>
