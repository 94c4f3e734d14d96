"""The layout a recording opens on (rerun's default blueprint), sized for a laptop screen.

Top row, in two halves: the map, the paths of every vehicle seen from straight above (the
paper's X-Y trajectories, Figs. 6b, 8 and 10b) with the vehicles' outlines on the ground and
X and Y axes in metres (``map_view``: only what lies flat, so nothing leans; over a 3-D
vehicle's drawn ground), and the 3-D view that follows the vehicle
(``EyeControls3D(tracking_entity=...)``) from behind and above (a 3-D vehicle: lower and more
from the side, ``EYE_3D``, over its drawn ground instead of the viewer's grid), its name stating
the arrow scales. Bottom row: tabs of time series side by side (``PANEL_TABS``): motion (speeds
and yaw rate; yaw angle; side-slip and curvature), loads per track, tensions and track forces,
the sprocket torques and powers, and a 3-D vehicle's body (height, roll and pitch, suspension
deflections; the tab its recording opens on). Each plot's legend sits in its top right corner
over a band the plot's initial y range leaves free (the curves fill the lower part), or is
hidden (the names show on hover) when it would need more than ``LEGEND_MAX_ENTRIES`` lines. A
scene with several vehicles gets one follow view per vehicle (tabs), one map with all of them,
and panels that hold the same quantity of every vehicle. The time panel opens following the
latest time (the end of the run); the blueprint and selection panels are collapsed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .checks import numbered
from .drawing import SCALES_TEXT, TIMELINE
from .map_view import AXES_ENTITY, framed

PANEL_TABS = (
    ("motion", (
        ("speeds [m/s], yaw rate [rad/s]", ("vx", "vy", "speed", "vt_right", "vt_left", "omega")),
        ("yaw angle [rad]", ("yaw",)),
        ("side-slip [rad], curvature [1/m]", ("beta", "kappa")))),
    ("loads", (
        ("loads, right track [N]", "load_right_"),
        ("loads, left track [N]", "load_left_"))),
    ("tensions and forces", (
        ("track tensions [N]", ("tension_front_right", "tension_rear_right",
                                "tension_front_left", "tension_rear_left")),
        ("track forces [N]", ("force_right", "force_left", "resistance_right", "resistance_left")))),
    ("drivetrain", (
        ("sprocket torque [N m]", ("sprocket_torque_right", "sprocket_torque_left")),
        ("sprocket power [W]", ("power_right", "power_left")))),
    ("3-D body", (
        ("height z [m], vertical speed vz [m/s]", ("z", "vz")),
        ("roll, pitch [rad]", ("roll", "pitch")),
        ("suspension deflection, right [m]", "deflection_right_"),
        ("suspension deflection, left [m]", "deflection_left_"))),
)
"""(tab, ((panel title, columns), ...)): columns a tuple of names, or a prefix of numbered names.
A tab or panel whose columns a run lacks is left out (the "3-D body" tab of a planar run)."""
OPENING_TAB_3D = "3-D body"
"""The tab a 3-D vehicle's recording opens on (a planar one opens on the first, "motion")."""

SCENE_PANEL_TABS = (
    ("motion", (
        ("forward speed vx [m/s]", ("vx",)),
        ("yaw rate omega [rad/s]", ("omega",)),
        ("yaw angle [rad]", ("yaw",)),
        ("side-slip beta [rad]", ("beta",)))),
    ("tracks", (
        ("track speeds [m/s]", ("vt_right", "vt_left")),
        ("track forces [N]", ("force_right", "force_left")))),
    ("loads", (
        ("loads, right track [N]", "load_right_"),
        ("loads, left track [N]", "load_left_"))),
)
"""The panels of a scene: one quantity (or two) of every vehicle each."""

LEGEND_MAX_ENTRIES = 8
LEGEND_BAND = 0.6
"""At most this top fraction of a plot's initial y range is left free for its legend (0.1 plus
0.075 per legend line: a line is about 20 px of a plot about 260 px high)."""
FOLLOW_DISTANCE = 1.6
"""The follow view's eye: this many hull lengths behind the vehicle, half that to its right and
0.55 of it above the ground (``VehicleView.eye``)."""
EYE_3D = (-0.6, -0.9, 0.4)
"""The follow eye of a 3-D vehicle, in follow distances: lower and more from the side, where the
ground's profile, the hull's pitch and the wheels' travel show."""
MAP_FOV = math.radians(55.0)
"""The viewer's vertical field of view, for the map's eye height."""


@dataclass
class VehicleView:
    """What the layout needs of one vehicle of a recording (``stream.PartStream.view``)."""

    root: str                  # "world/vehicle"
    plots_root: str            # "plots"
    names: tuple               # its columns
    start: tuple               # (x, y, yaw) of the first row [m, m, rad]
    length: float              # hull length [m]
    bounds: tuple              # (x_min, x_max, y_min, y_max) of its ground paths [m]
    ranges: dict = field(default_factory=dict)   # column -> (min, max) of its finite values
    label: str | None = None   # the vehicle's name in a scene
    base: float = 0.0          # m: the ground's height under the start (a 3-D vehicle's z - H)
    grid: bool = True          # the follow view shows the viewer's grid (not over a drawn ground)
    eye: tuple = (-1.0, -0.5, 0.55)   # the follow eye from the start: along x, y (hull), up [follow distances]


def panels(tabs, vehicles) -> list:
    """(tab, [(title, [entity paths], [(min, max)])]) of the panels with any column present."""
    out = []
    for tab, specs in tabs:
        views = []
        for title, columns in specs:
            paths, ranges = [], []
            names_of = (lambda v: numbered(v.names, columns)) if isinstance(columns, str) else \
                (lambda v: [k for k in columns if k in v.names])
            for v in vehicles:
                for k in names_of(v):
                    paths.append(f"/{v.plots_root}/{k}")
                    if k in v.ranges:
                        ranges.append(v.ranges[k])
            if paths:
                views.append((title, paths, ranges))
        if views:
            out.append((tab, views))
    return out


def legend_room(ranges, entries: int):
    """(y range with the legend's band free at the top, legend visible) of one plot."""
    if not ranges or entries > LEGEND_MAX_ENTRIES:
        return None, entries <= LEGEND_MAX_ENTRIES
    lo, hi = min(r[0] for r in ranges), max(r[1] for r in ranges)
    span = hi - lo if hi > lo else max(abs(hi), 1.0) * 0.2
    band = min(LEGEND_BAND, 0.1 + 0.075 * entries)
    bottom = lo - 0.05 * span
    return (bottom, bottom + (hi - bottom) / (1.0 - band)), True


def time_series(title: str, paths, ranges, origin: str):
    import rerun.blueprint as rrb

    y_range, shown = legend_room(ranges, len(paths))
    axis = rrb.ScalarAxis(range=y_range, zoom_lock=False) if y_range else None
    return rrb.TimeSeriesView(name=title, origin=f"/{origin}", contents=paths, axis_y=axis,
                              plot_legend=rrb.PlotLegend(corner="RightTop", visible=shown))


def follow_eye(v: VehicleView):
    """Orbital eye behind, right of and above the vehicle's start (heights from the ground under
    it, ``v.base``), tracking its CoG point (``<root>/cog``: the viewer follows an entity with
    something drawn, not a bare transform), so it keeps that offset (in the world frame) as the
    vehicle moves, up and down a 3-D vehicle's ground too."""
    import rerun.blueprint as rrb

    x, y, yaw = v.start
    d = FOLLOW_DISTANCE * v.length
    c, s = math.cos(yaw), math.sin(yaw)
    bx, by, up = (d * k for k in v.eye)       # body frame: behind, to the right, above
    return rrb.EyeControls3D(kind="Orbital", position=[x + c * bx - s * by, y + s * bx + c * by, v.base + up],
                             look_target=[x, y, v.base + 0.5], eye_up=[0.0, 0.0, 1.0],
                             tracking_entity=f"/{v.root}/cog")


def map_eye(bounds):
    """Eye straight above the middle of ``bounds``, high enough to see all of it (x right, y up)."""
    import rerun.blueprint as rrb

    x0, x1, y0, y1 = bounds
    extent = max(x1 - x0, (y1 - y0) * 1.25, 10.0) * 1.15
    height = 0.5 * extent / math.tan(0.5 * MAP_FOV)
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    return rrb.EyeControls3D(kind="Orbital", position=[cx, cy - 1e-3 * height, height],
                             look_target=[cx, cy, 0.0], eye_up=[0.0, 1.0, 0.0])


def union(bounds):
    """The box (x_min, x_max, y_min, y_max) round several."""
    b = list(bounds)
    return (min(v[0] for v in b), max(v[1] for v in b), min(v[2] for v in b), max(v[3] for v in b))


def blueprint(vehicles, scene: bool = False, extra_bounds=()):
    """The default layout of a recording of ``vehicles`` (``VehicleView``s); ``scene`` picks the
    scene's panels and view names; ``extra_bounds`` widen the map (boxes)."""
    import rerun.blueprint as rrb

    follow = [rrb.Spatial3DView(
        name=f"{v.label or 'vehicle'} (followed; {SCALES_TEXT})", origin="/world",
        contents=["+ /world/**", f"- /{AXES_ENTITY}/**"]
                 + [f"- /{w.root}/footprint" for w in vehicles]
                 + [f"- /world/path/{w.root.split('/', 1)[1]}/name" for w in vehicles],
        line_grid=rrb.LineGrid3D(visible=v.grid), eye_controls=follow_eye(v)) for v in vehicles]
    # The map: only what lies flat on the ground (map_view), so nothing leans in its perspective;
    # a 3-D vehicle's drawn ground too.
    grounded = not all(v.grid for v in vehicles)
    contents = ["+ /world/path/**", "+ /world/obstacles/**", f"+ /{AXES_ENTITY}/**"] + (["+ /world/ground/**"] if grounded else [])
    for v in vehicles:
        contents += [f"+ /{v.root}/footprint", f"+ /{v.root}/sensor"]
    colours = "CoG in each vehicle's colour" if scene else "CoG yellow"
    top_down = rrb.Spatial3DView(name=f"map: ground paths from above, X-Y in m ({colours}, sensor magenta)",
                                 origin="/world", contents=contents,
                                 line_grid=rrb.LineGrid3D(visible=False),
                                 eye_controls=map_eye(framed(union([v.bounds for v in vehicles] + list(extra_bounds)))))
    tabs, names = [], []
    for tab, views in panels(SCENE_PANEL_TABS if scene else PANEL_TABS, vehicles):
        plots = [time_series(title, paths, ranges, "plots" if scene else vehicles[0].plots_root)
                 for title, paths, ranges in views]
        tabs.append(rrb.Horizontal(*plots, name=tab))
        names.append(tab)
    top = rrb.Horizontal(top_down, follow[0] if len(follow) == 1 else rrb.Tabs(*follow))
    active = names.index(OPENING_TAB_3D) if OPENING_TAB_3D in names else None
    layout = rrb.Vertical(top, rrb.Tabs(*tabs, active_tab=active), row_shares=[3, 2]) if tabs else top
    return rrb.Blueprint(layout, rrb.TimePanel(timeline=TIMELINE, play_state="following", state="collapsed"),
                         rrb.BlueprintPanel(state="collapsed"), rrb.SelectionPanel(state="collapsed"))
