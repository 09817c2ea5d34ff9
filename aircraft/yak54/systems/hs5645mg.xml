<?xml version="1.0"?>
<!--
  HS5645MG servo of thesis Appendix A on the four channels. Angles in radians; servo-horn angle
  = surface angle (1:1 linkage); the throttle channel works on the servo angle, -50..+50 deg =
  throttle 0..1 (Table A.2).

    command -> dead zone +-0.1 deg (0 inside, u -+ 0.1 deg outside, as Simulink's Dead Zone)
            -> S(s) = 729/(s^2 + 48 s + 729), eq. (A.1) (wn 27 rad/s, zeta 0.889; Tustin)
            -> rate limit 500 deg/s -> transport delay 23 ms -> travel +-50 deg

  The rate limit acts on the surface position (the output), so it never lets the surface
  move faster than 500 deg/s; with (A.1) it binds for steps larger than 46.7 deg (a step A
  peaks at 10.7 A per second). The delay is quantised to the frame: at 200 Hz the effective
  dead time is the value measured in tests/test_plant_servo.py.
-->
<system name="hs5645mg-servos">
  <channel name="aileron-servo">
    <!-- delta_a, + = positive rolling moment -->
    <actuator name="fcs/aileron-servo-in-rad">
      <input>fcs/aileron-cmd-total-rad</input>
      <deadband_width> 0.0034906585 </deadband_width>
      <clipto> <min> -0.8726646260 </min> <max> 0.8726646260 </max> </clipto>
    </actuator>
    <second_order_filter name="fcs/aileron-servo-tf-rad">
      <input>fcs/aileron-servo-in-rad</input>
      <c1> 0.0 </c1> <c2> 0.0 </c2> <c3> 729.0 </c3>
      <c4> 1.0 </c4> <c5> 48.0 </c5> <c6> 729.0 </c6>
    </second_order_filter>
    <actuator name="fcs/aileron-servo-pos-rad">
      <input>fcs/aileron-servo-tf-rad</input>
      <rate_limit> 8.7266462600 </rate_limit>
      <delay type="time"> 0.023 </delay>
      <clipto> <min> -0.8726646260 </min> <max> 0.8726646260 </max> </clipto>
    </actuator>
  </channel>
  <channel name="elevator-servo">
    <!-- delta_e, + = trailing edge down -->
    <actuator name="fcs/elevator-servo-in-rad">
      <input>fcs/elevator-cmd-total-rad</input>
      <deadband_width> 0.0034906585 </deadband_width>
      <clipto> <min> -0.8726646260 </min> <max> 0.8726646260 </max> </clipto>
    </actuator>
    <second_order_filter name="fcs/elevator-servo-tf-rad">
      <input>fcs/elevator-servo-in-rad</input>
      <c1> 0.0 </c1> <c2> 0.0 </c2> <c3> 729.0 </c3>
      <c4> 1.0 </c4> <c5> 48.0 </c5> <c6> 729.0 </c6>
    </second_order_filter>
    <actuator name="fcs/elevator-servo-pos-rad">
      <input>fcs/elevator-servo-tf-rad</input>
      <rate_limit> 8.7266462600 </rate_limit>
      <delay type="time"> 0.023 </delay>
      <clipto> <min> -0.8726646260 </min> <max> 0.8726646260 </max> </clipto>
    </actuator>
  </channel>
  <channel name="rudder-servo">
    <!-- delta_r, + = trailing edge left -->
    <actuator name="fcs/rudder-servo-in-rad">
      <input>fcs/rudder-cmd-total-rad</input>
      <deadband_width> 0.0034906585 </deadband_width>
      <clipto> <min> -0.8726646260 </min> <max> 0.8726646260 </max> </clipto>
    </actuator>
    <second_order_filter name="fcs/rudder-servo-tf-rad">
      <input>fcs/rudder-servo-in-rad</input>
      <c1> 0.0 </c1> <c2> 0.0 </c2> <c3> 729.0 </c3>
      <c4> 1.0 </c4> <c5> 48.0 </c5> <c6> 729.0 </c6>
    </second_order_filter>
    <actuator name="fcs/rudder-servo-pos-rad">
      <input>fcs/rudder-servo-tf-rad</input>
      <rate_limit> 8.7266462600 </rate_limit>
      <delay type="time"> 0.023 </delay>
      <clipto> <min> -0.8726646260 </min> <max> 0.8726646260 </max> </clipto>
    </actuator>
  </channel>
  <channel name="throttle-servo">
    <!-- throttle servo angle, -50 deg = closed, +50 deg = open -->
    <actuator name="fcs/throttle-servo-in-rad">
      <input>fcs/throttle-cmd-total-rad</input>
      <deadband_width> 0.0034906585 </deadband_width>
      <clipto> <min> -0.8726646260 </min> <max> 0.8726646260 </max> </clipto>
    </actuator>
    <second_order_filter name="fcs/throttle-servo-tf-rad">
      <input>fcs/throttle-servo-in-rad</input>
      <c1> 0.0 </c1> <c2> 0.0 </c2> <c3> 729.0 </c3>
      <c4> 1.0 </c4> <c5> 48.0 </c5> <c6> 729.0 </c6>
    </second_order_filter>
    <actuator name="fcs/throttle-servo-pos-rad">
      <input>fcs/throttle-servo-tf-rad</input>
      <rate_limit> 8.7266462600 </rate_limit>
      <delay type="time"> 0.023 </delay>
      <clipto> <min> -0.8726646260 </min> <max> 0.8726646260 </max> </clipto>
    </actuator>
  </channel>
</system>
