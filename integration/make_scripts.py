"""Write the JSBSim scripts and initial-condition files of the shipped flights from the schedules.

    .venv/bin/python -m integration.make_scripts        # integration/scripts/*.xml, the initfiles

Deterministic: the files are committed, and a test checks they are what this writes.

* ``aircraft/compound_gyroplane/reset00.xml``: JSBSim's default initial conditions (level flight
  at 800 ft and 200 ft/s, heading north): the aircraft has no landing procedure, so it starts
  airborne.
* ``aircraft/compound_gyroplane/schedule_start.xml``: the schedules' start (their first airspeed).
* ``scripts/adverse.xml``, ``scripts/fixed.xml``: the level acceleration of ``rotor-fmu fly``
  (hold the start speed 8 s, +8 ft/s^2 to 700 ft/s, hold to the end) as JSBSim events. The
  rotor's settings follow the schedule at the aircraft's true airspeed, as ``rotor-fmu fly
  --schedule`` sets them: one continuous event sets each from a JSBSim table of
  ``velocities/vt-fps`` (the schedule's rows: linear between them, held beyond the ends). The
  speed command ramps (FG_RAMP) along the profile. The loops of integration/controllers.py
  follow ``ap/airspeed-cmd-fps``, ``ap/altitude-cmd-ft`` and ``ap/alpha-s-cmd-deg``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from .harness import AIRCRAFT_NAME, AIRCRAFT_ROOT
from .schedule import SCHEDULE_NAMES, load_schedule

AIRCRAFT_DIR = AIRCRAFT_ROOT / "aircraft" / AIRCRAFT_NAME
SCRIPTS_DIR = AIRCRAFT_ROOT / "scripts"
ALTITUDE_FT = 800.0
HOLD_S = 8.0
ACCEL_FTS2 = 8.0
V_END_FTS = 700.0
END_HOLD_S = 20.0


def initfile(name: str, altitude_ft: float, v_fts: float, note: str) -> str:
    return f"""<?xml version="1.0"?>
<!-- {note} Written by integration/make_scripts.py. -->
<initialize name="{name}">
  <altitude unit="FT"> {altitude_ft:g} </altitude>
  <vt unit="FT/SEC"> {v_fts:g} </vt>
  <gamma unit="DEG"> 0.0 </gamma>
  <theta unit="DEG"> 0.0 </theta>
  <phi unit="DEG"> 0.0 </phi>
  <psi unit="DEG"> 0.0 </psi>
  <beta unit="DEG"> 0.0 </beta>
  <latitude unit="DEG"> 47.0 </latitude>
  <longitude unit="DEG"> 11.0 </longitude>
  <!-- no <running>: JSBSim would start the turboprops at full N1 on every reset to these
       conditions; the harness starts them once (propulsion/set-running) and lets them settle -->
</initialize>
"""


def _set(name: str, value: float, tc: float | None = None) -> str:
    ramp = f' action="FG_RAMP" tc="{tc:.4f}"' if tc else ""
    return f'      <set name="{name}" value="{value:.4f}"{ramp}/>'


def _table_set(name: str, v_fts, values) -> str:
    """A <set> of name to the schedule's column as a JSBSim table of the true airspeed: linear
    between the rows and held beyond the ends, as Schedule.at."""
    rows = "\n".join(f"              {v:9.3f} {x:12.6f}" for v, x in zip(v_fts, values))
    return f"""      <set name="{name}">
        <function>
          <table>
            <independentVar lookup="row">velocities/vt-fps</independentVar>
            <tableData>
{rows}
            </tableData>
          </table>
        </function>
      </set>"""


def script(schedule_name: str) -> str:
    sched = load_schedule(schedule_name)
    v0 = sched.v_min_fts
    ramp_s = (V_END_FTS - v0) / ACCEL_FTS2
    end_s = HOLD_S + ramp_s + END_HOLD_S
    events = [
        f"""    <event name="start: the schedule's first row, the loops' commands">
      <condition> simulation/sim-time-sec ge 0.0 </condition>
{_set("ap/airspeed-cmd-fps", v0)}
{_set("ap/airspeed-goal-fps", V_END_FTS)}
{_set("ap/altitude-cmd-ft", ALTITUDE_FT)}
{_set("ap/rotor-lift-cmd-lbs", float(sched.lift_lbf[0]))}
{_set("fcs/a1-cmd-deg", 0.0)}
    </event>""",
        f"""    <event name="accelerate: {ACCEL_FTS2:g} ft/s^2 to {V_END_FTS:g} ft/s">
      <condition> simulation/sim-time-sec ge {HOLD_S:g} </condition>
{_set("ap/airspeed-cmd-fps", V_END_FTS, ramp_s)}
    </event>""",
    ]
    events.append(
        f"""    <event name="schedule: the rotor settings at the airspeed" continuous="true">
      <condition> simulation/sim-time-sec ge 0.0 </condition>
{_table_set("ap/alpha-s-cmd-deg", sched.v_fts, sched.alpha_s_deg)}
{_table_set("fcs/b1-cmd-deg", sched.v_fts, sched.b1_deg)}
{_table_set("fcs/theta0-cmd-deg", sched.v_fts, sched.theta0_deg)}
    </event>"""
    )
    body = "\n\n".join(events)
    return f"""<?xml version="1.0"?>
<!--
  The {sched.name} schedule flown as a JSBSim script: level acceleration at {ALTITUDE_FT:g} ft from
  {v0:g} to {V_END_FTS:g} ft/s. Fly it with the rotor coupled: rotor-fmu fly with the option
  script integration/scripts/{schedule_name}.xml (or schedule {schedule_name}; no double dash in an
  XML comment).
  Written by integration/make_scripts.py from integration/data/schedule_{schedule_name}.csv.
-->
<runscript name="compound gyroplane, {sched.name} schedule">
  <use aircraft="{AIRCRAFT_NAME}" initialize="schedule_start"/>
  <run start="0.0" end="{end_s:g}" dt="0.005">

{body}

  </run>
</runscript>
"""


def files() -> dict[Path, str]:
    out = {
        AIRCRAFT_DIR / "reset00.xml": initfile(
            "reset00", ALTITUDE_FT, 200.0, "JSBSim's default initial conditions: level at 800 ft, 200 ft/s."
        ),
        AIRCRAFT_DIR / "schedule_start.xml": initfile(
            "schedule_start",
            ALTITUDE_FT,
            load_schedule("adverse").v_min_fts,
            "The schedules' start: level at 800 ft and their first airspeed.",
        ),
    }
    for name in SCHEDULE_NAMES:
        out[SCRIPTS_DIR / f"{name}.xml"] = script(name)
    return out


def main(argv=None) -> int:
    argparse.ArgumentParser(description=__doc__.split("\n")[0]).parse_args(argv)
    for path, text in files().items():
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
