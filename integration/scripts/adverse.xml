<?xml version="1.0"?>
<!--
  The adverse schedule flown as a JSBSim script: level acceleration at 800 ft from
  200 to 700 ft/s. Fly it with the rotor coupled: rotor-fmu fly with the option
  script integration/scripts/adverse.xml (or schedule adverse; no double dash in an
  XML comment).
  Written by integration/make_scripts.py from integration/data/schedule_adverse.csv.
-->
<runscript name="compound gyroplane, adverse schedule">
  <use aircraft="compound_gyroplane" initialize="schedule_start"/>
  <run start="0.0" end="90.5" dt="0.005">

    <event name="start: the schedule's first row, the loops' commands">
      <condition> simulation/sim-time-sec ge 0.0 </condition>
      <set name="ap/airspeed-cmd-fps" value="200.0000"/>
      <set name="ap/airspeed-goal-fps" value="700.0000"/>
      <set name="ap/altitude-cmd-ft" value="800.0000"/>
      <set name="ap/rotor-lift-cmd-lbs" value="3000.0000"/>
      <set name="fcs/a1-cmd-deg" value="0.0000"/>
    </event>

    <event name="accelerate: 8 ft/s^2 to 700 ft/s">
      <condition> simulation/sim-time-sec ge 8 </condition>
      <set name="ap/airspeed-cmd-fps" value="700.0000" action="FG_RAMP" tc="62.5000"/>
    </event>

    <event name="schedule: the rotor settings at the airspeed" continuous="true">
      <condition> simulation/sim-time-sec ge 0.0 </condition>
      <set name="ap/alpha-s-cmd-deg">
        <function>
          <table>
            <independentVar lookup="row">velocities/vt-fps</independentVar>
            <tableData>
                200.000     5.000000
                300.000     5.000000
                400.000     5.000000
                500.000     5.000000
                560.000     5.000000
                620.000     3.000000
                660.000     2.000000
                700.000     1.000000
            </tableData>
          </table>
        </function>
      </set>
      <set name="fcs/b1-cmd-deg">
        <function>
          <table>
            <independentVar lookup="row">velocities/vt-fps</independentVar>
            <tableData>
                200.000     0.000000
                300.000     0.000000
                400.000     0.000000
                500.000     0.000000
                560.000     0.000000
                620.000   -12.000000
                660.000   -15.000000
                700.000   -15.000000
            </tableData>
          </table>
        </function>
      </set>
      <set name="fcs/theta0-cmd-deg">
        <function>
          <table>
            <independentVar lookup="row">velocities/vt-fps</independentVar>
            <tableData>
                200.000     0.732400
                300.000    -0.433300
                400.000    -1.216900
                500.000    -2.008900
                560.000    -2.664900
                620.000   -11.421700
                660.000   -13.358800
                700.000   -12.751500
            </tableData>
          </table>
        </function>
      </set>
    </event>

  </run>
</runscript>
