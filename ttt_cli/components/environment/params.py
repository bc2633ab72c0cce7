"""Workbook rows of the flight environment: the mission (the workbook's own sheets or a library
mission), the day (temperature offset) and the mission waypoints (the Mission sheet)."""
from __future__ import annotations

from ...framework.schema import ColumnSpec, ParamSpec, TableSpec
from . import library

P = ParamSpec

ENVIRONMENT = (
    P("environment.temp_offset", 0.0, "degF", "ambient temperature offset from the standard day (hot day > 0)",
      "the paper flies a standard day (U.S. Standard Atmosphere 1976, NOAA-S/T 76-1562); +27 degF is ISA + 15 K, "
      "a common hot-day rating (MIL-HDBK-310 (1997) climatic extremes are hotter)", -90.0, 90.0, difference=True),
    P("environment.mission", library.WORKBOOK, "",
      "mission flown: 'workbook' (this workbook's Mission and HeatLoads sheets) or a library mission, whose "
      "waypoints, heat loads, day and initial conditions replace them (`ttt missions` lists the library)",
      "ttt mission library (README 'Missions')", kind="choice",
      choices=(library.WORKBOOK,) + library.mission_names(), expands=library.mission_expansion),
)

# The default Mission sheet is the library's strike mission (ttt_cli/data/missions/strike.toml): the
# generic high-low-high mission in the shape of the paper's Fig. 3.
MISSION_ROWS = library.default_rows(library.MISSION_SHEET)

MISSION = TableSpec(
    sheet="Mission",
    description="waypoints: mission time, Mach number, altitude (PCHIP-interpolated between them)",
    columns=(
        ColumnSpec("time", "min", "mission time of the waypoint", 0.0, 1440.0),
        ColumnSpec("mach", "-", "flight Mach number (0: standing on the ground)", 0.0, 0.95),
        ColumnSpec("altitude", "ft", "geometric altitude", -1000.0, 60000.0),
    ),
    default_rows=MISSION_ROWS,
    key="time",
    min_rows=2,
)
