"""multinav: coordinated motion planning of many wheeled robots, from Python.

    import multinav
    result = multinav.run("crossing", planner="pfm", strategy=2, preset="safe")
    print(result.collision_free, result.total_travel_time_s)
    print(result.robots[0].path[:3])      # numpy array, one row per sample: t, x, y, heading_deg
    result.plot(png="crossing.png")

Bad input raises ValueError with the message the `multinav` command line prints. The C++ run
releases the GIL; a planner written in Python (any object with ``plan(request) -> (deviation_rad,
accel)``) takes it back for each call.
"""

from dataclasses import dataclass

import numpy as np

from ._multinav import (
    ROBOT_PALETTE,
    ROLES,
    STATE_COLUMNS,
    PlanRequest,
    Scene,
    builtin_scenes,
    check_scene,
    circle_scene,
    load_scene,
    parse_scene,
    planners,
    random_scene,
)

__all__ = [
    "ROBOT_PALETTE",
    "ROLES",
    "PlanRequest",
    "Result",
    "RobotResult",
    "Scene",
    "builtin_scenes",
    "check_scene",
    "circle_scene",
    "load_scene",
    "parse_scene",
    "planners",
    "random_scene",
    "run",
    "Simulation",
    "STATE_COLUMNS",
]

# Column order of RobotResult.path. Result.decisions["role"] is an index into ROLES; ROBOT_PALETTE
# is the path plot's and the viewer's robot colours ("#rrggbb"): both come from the native module.
PATH_COLUMNS = ("t_s", "x_m", "y_m", "heading_deg")
# STATE_COLUMNS (from the native module, where the rows are made): the columns of
# Simulation.states and PlanRequest.robots; phase 0 moving, 1 approach, 2 parked; then each robot's
# own model (radius_m, v_max, a_min, a_max, b_max).


@dataclass(frozen=True)
class RobotResult:
    """One robot's outcome; ``path`` has one row per sample: t [s], x [m], y [m], heading [deg].

    ``radius_m``, ``v_max``, ``a_min``, ``a_max``, ``b_max``: the robot's own model (its scene
    keys over the parameters in force), with which it ran.
    """

    id: int
    reached: bool
    travel_time_s: float
    straight_line_time_s: float
    intervals: int
    violations: int
    radius_m: float
    v_max: float
    a_min: float
    a_max: float
    b_max: float
    path: np.ndarray


class Result:
    """A finished run.

    ``planner`` and ``strategy`` say what ran (the strategy asked for, else the planner's own
    default: run(..., strategy=None), as ``multinav run`` without ``--strategy``). Summary numbers are attributes, named as in the report (collision_free, all_reached,
    robot_contacts, wall_contacts, total_travel_time_s, straight_line_time_sum_s, min_clearance_m,
    max_tracking_error_m, end_time_s, intervals_run, planner_calls, violations, planning_cpu_s,
    physics_cpu_s, and ``stuck``, the robots stuck at the end as a list of dicts {id, position,
    since_s, behind}, empty when none: the C++ field table of coordination/result_fields.hpp,
    docs/report-format.md). ``contacts`` and
    ``decisions`` are numpy structured arrays (robots as indices into the scene; contact b = -1 is
    the wall).
    """

    def __init__(self, native):
        self._native = native
        self.planner = native.planner
        self.strategy = native.strategy
        self.scene = native.scene
        self.robots = [RobotResult(**r) for r in native.robots]
        self.contacts = native.contacts
        self.decisions = native.decisions
        for key, value in native.summary.items():
            setattr(self, key, value)

    def report_json(self):
        """The report (docs/report-format.md) as the text `multinav run --report` writes."""
        return self._native.report_json()

    def save_report(self, path):
        self._native.save_report(str(path))

    def plot(self, png="", svg="", pdf="", size=0):
        """Draws the path plot, as `multinav render REPORT --plot ...` would."""
        self._native.plot(str(png), str(svg), str(pdf), int(size))

    def __repr__(self):
        return (
            f"<multinav.Result {self.scene.name}, planner {self.planner}: "
            f"collision_free={self.collision_free} all_reached={self.all_reached} "
            f"T={self.total_travel_time_s:.2f} s>"
        )


def _options(
    strategy=None,
    preset="safe",
    params=None,
    box2d=True,
    path_every=0.25,
    net="",
    max_memory=None,
    max_steps=None,
):
    """run()'s and Simulation()'s options (written here once) as the native options value."""
    from ._multinav import _RunOptions

    o = _RunOptions()
    # None: the planner's own default, as `multinav run` without --strategy.
    o.strategy = None if strategy is None else int(strategy)
    o.preset = str(preset)
    o.params = params
    o.executor = "box2d" if box2d else "analytic"
    o.path_every_s = float(path_every)
    o.net_path = str(net)
    if max_memory is not None:
        o.max_memory_bytes = int(max_memory)
    if max_steps is not None:
        o.max_physics_steps = int(max_steps)
    return o


def _with_run_options(function):
    """Gives `function(..., *options, **keywords)` the signature of _options' parameters (help())."""
    import inspect

    own = list(inspect.signature(function).parameters.values())[:-2]
    options = list(inspect.signature(_options).parameters.values())
    function.__signature__ = inspect.Signature(own + options)
    return function


def _scene_argument(scene):
    """A Scene as it is; a file path or a built-in name as text."""
    return scene if isinstance(scene, Scene) else str(scene)


@_with_run_options
def run(scene, planner=None, *options, **keywords):
    """Runs a scene (a Scene, a file path or a built-in name) like `multinav run`.

    planner: a registered name (see planners()), None for the default, or a Python object with
    ``plan(request) -> (deviation_rad, accel)``; params: overrides, as ``--param NAME=VALUE``;
    max_memory [bytes] and max_steps: the budgets of ``--max-memory`` and ``--max-steps`` (None:
    their defaults, 4 GiB and 10^7). A run past a budget raises ValueError before it starts;
    Ctrl-C raises KeyboardInterrupt within one planning interval.
    """
    from ._multinav import _run

    native = _run(_scene_argument(scene), planner, _options(*options, **keywords))
    return Result(native)


def _native_property(name):
    """A read-only property that forwards to the same attribute of self._native."""
    return property(lambda self: getattr(self._native, name))


class Simulation:
    """The step API: a run advanced one planning interval at a time (the arguments are run()'s).

    One call at a time: a call made while another is under way (from the Simulation's own
    planner, or from another thread) raises RuntimeError. Between steps, ``states`` (one row
    per robot, STATE_COLUMNS), ``decisions`` and ``contacts`` (so far), ``time_s`` and ``intervals_run`` show where the run is; ``finish()`` gives the
    Result that run() would have returned.
    """

    @_with_run_options
    def __init__(self, scene, planner=None, *options, **keywords):
        from ._multinav import _simulation

        options = _options(*options, **keywords)
        self._native = _simulation(_scene_argument(scene), planner, options)

    def step(self):
        self._native.step()

    # Read-only views of the native simulation's state.
    done = _native_property("done")
    time_s = _native_property("time_s")
    intervals_run = _native_property("intervals_run")
    states = _native_property("states")
    decisions = _native_property("decisions")
    contacts = _native_property("contacts")

    def finish(self):
        return Result(self._native.finish())
