<?xml version="1.0"?>
<!--
  22x10 in two-blade wooden propeller (JXF/JXR type, thesis Appendix A).
  No measured data for this propeller was found. C_THRUST and C_POWER are the measured shape of
  the APC 18x8E (bundled with JSBSim, PER3 data at 10000 rpm) with the advance ratio stretched by
  the pitch/diameter ratio (10/22)/(8/18) = 1.0227, C_THRUST x1.05 and C_POWER x1.40 (wider,
  thicker wooden blades absorb more power at the same J). Beyond zero thrust the tables are
  extended linearly to windmilling. Checks in aircraft/yak54/README.md: static thrust about
  12-13 kgf at 6800 rpm for about 4.3 hp, matching the hobby figures quoted for 50-55cc engines.
  ixx: blade 0.11 kg, (1/12) m D^2 = 2.9e-3 kg m^2, plus spinner, hub and crankshaft -> 4.0e-3.
-->
<propeller name="JXF_22x10" version="1.1">
  <ixx unit="KG*M2"> 4.0e-03 </ixx>
  <diameter unit="IN"> 22 </diameter>
  <numblades> 2 </numblades>
  <gearratio> 1.0 </gearratio>
  <constspeed> 0 </constspeed>

  <table name="C_THRUST" type="internal">
    <tableData>
        0.0000  0.0878
        0.0414  0.0846
        0.0827  0.0810
        0.1242  0.0769
        0.1656  0.0722
        0.2069  0.0672
        0.2483  0.0615
        0.2897  0.0553
        0.3311  0.0487
        0.3725  0.0417
        0.4139  0.0343
        0.4552  0.0267
        0.4966  0.0190
        0.5380  0.0112
        0.5794  0.0037
        0.6000  -0.0001
        0.8000  -0.0400
        1.2000  -0.1200
    </tableData>
  </table>

  <table name="C_POWER" type="internal">
    <tableData>
        0.0000  0.0350
        0.0414  0.0357
        0.0827  0.0361
        0.1242  0.0363
        0.1656  0.0361
        0.2069  0.0356
        0.2483  0.0346
        0.2897  0.0330
        0.3311  0.0311
        0.3725  0.0284
        0.4139  0.0253
        0.4552  0.0217
        0.4966  0.0176
        0.5380  0.0130
        0.5794  0.0081
        0.6000  0.0056
        0.8000  -0.0150
        1.2000  -0.0600
    </tableData>
  </table>
</propeller>
