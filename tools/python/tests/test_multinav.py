"""pytest suite of the Python bindings (run by ctest as python_tests, see tools/python)."""

import json

import numpy as np
import pytest

import multinav


class PyStraight:
    """The straight planner in Python: no deviation, full acceleration (planners/straight_planner)."""

    name = "py-straight"

    def __init__(self):
        self.calls = 0

    def plan(self, request):
        self.calls += 1
        return 0.0, request.params["a_max"]


def test_scene_load_generate_validate(tmp_path):
    s = multinav.load_scene("crossing")
    assert len(s) == s.starts.shape[0] == s.goals.shape[0]
    assert "crossing" in multinav.builtin_scenes()
    r = multinav.random_scene(robots=6, seed=3)
    assert len(r) == 6
    path = tmp_path / "r.json"
    r.save(str(path))
    again = multinav.load_scene(path)
    assert np.array_equal(again.starts, r.starts)
    assert multinav.parse_scene(r.to_json()).ids == r.ids
    params = multinav.check_scene(r, preset="paper")
    assert params["dt_s"] == 16
    assert len(multinav.circle_scene(8)) == 8


def test_run_result_arrays():
    res = multinav.run("crossing", planner="pfm", strategy=2, preset="safe")
    assert res.collision_free and res.all_reached
    assert len(res.robots) == len(multinav.load_scene("crossing"))
    path = res.robots[0].path
    assert path.ndim == 2 and path.shape[1] == 4 and path.shape[0] > 10
    assert np.all(np.diff(path[:, 0]) > 0)
    assert res.total_travel_time_s == pytest.approx(
        sum(r.travel_time_s for r in res.robots)
    )
    assert res.decisions.dtype.names[:4] == ("interval", "round", "robot", "critical")
    assert len(res.decisions) > 0
    assert res.contacts.dtype.names == ("t", "a", "b", "x", "y")
    report = json.loads(res.report_json())
    assert report["format"] == "multinav-report/1"


CORRIDOR_SWAP = json.dumps(
    {
        "name": "corridor-swap",
        "arena": [12, 2],
        "params": {"time_limit_s": 120},
        "robots": [
            {"id": 1, "start": [1, 1], "goal": [11, 1]},
            {"id": 2, "start": [11, 1], "goal": [1, 1], "heading_deg": 180},
        ],
    }
)


def test_stuck_robots_are_listed_with_whom_and_since_when():
    # Two robots swapping the ends of a corridor too narrow to pass (issue 25).
    res = multinav.run(multinav.parse_scene(CORRIDOR_SWAP))
    assert not res.all_reached
    assert [(s["id"], s["behind"], s["since_s"]) for s in res.stuck] == [
        (1, [2], 24.0),
        (2, [1], 52.0),
    ]
    assert res.stuck[0]["position"][0] < res.stuck[1]["position"][0]
    assert json.loads(res.report_json())["stuck"] == res.stuck
    complete = multinav.run("crossing")
    assert complete.all_reached and complete.stuck == []
    assert "stuck" not in json.loads(complete.report_json())


def test_role_codes_index_roles_and_the_palette_is_the_plots():
    res = multinav.run("crossing", planner="pfm", strategy=2, preset="safe")
    report = json.loads(res.report_json())
    assert len(report["decisions"]) == len(res.decisions) > 0
    names = [multinav.ROLES[code] for code in res.decisions["role"]]
    assert names == [d["role"] for d in report["decisions"]]
    assert "partial" in names
    palette = multinav.ROBOT_PALETTE
    assert len(set(palette)) == len(palette) >= 7
    assert all(len(c) == 7 and c[0] == "#" and int(c[1:], 16) >= 0 for c in palette)


def test_contacts_are_reported():
    res = multinav.run("head-on", planner="straight", strategy=1)
    assert not res.collision_free
    assert len(res.contacts) > 0 and res.robot_contacts > 0


def test_each_planner_runs_its_own_strategy_unless_asked():
    """As `multinav run`: orca runs Strategy 1 by default, the others 2; an explicit one wins."""
    orca = multinav.run("head-on", planner="orca", path_every=0)
    assert orca.strategy == 1
    assert json.loads(orca.report_json())["strategy"] == 1
    one = multinav.run("head-on", planner="orca", strategy=1, path_every=0)
    two = multinav.run("head-on", planner="orca", strategy=2, path_every=0)
    assert two.strategy == 2
    # Not only labelled: the default run is Strategy 1's, and Strategy 2's differs.
    assert orca.total_travel_time_s == one.total_travel_time_s
    assert orca.planner_calls == one.planner_calls
    assert two.total_travel_time_s != one.total_travel_time_s
    for planner in ("nn", "pfm", "straight"):
        assert multinav.run("head-on", planner=planner, path_every=0).strategy == 2
    sim = multinav.Simulation("head-on", planner="orca", path_every=0)
    while not sim.done:
        sim.step()
    assert sim.finish().strategy == 1


def test_params_override():
    res = multinav.run("crossing", planner="pfm", params={"dt_s": 4})
    assert json.loads(res.report_json())["params"]["dt_s"] == 4


@pytest.mark.parametrize("scene", ["head-on", "crossing", "paper-1"])
def test_python_planner_matches_cpp(scene):
    cpp = multinav.run(scene, planner="straight", strategy=2)
    planner = PyStraight()
    py = multinav.run(scene, planner=planner, strategy=2)
    assert planner.calls > 0
    assert py.planner == "py-straight"
    assert py.collision_free == cpp.collision_free
    assert py.all_reached == cpp.all_reached
    assert py.robot_contacts == cpp.robot_contacts
    assert [r.travel_time_s for r in py.robots] == [r.travel_time_s for r in cpp.robots]
    assert np.array_equal(py.robots[0].path, cpp.robots[0].path)


def test_python_planner_is_used():
    """A Python planner that differs from straight changes the outcome (the test can fail)."""

    class Swerve:
        def plan(self, request):
            return 0.3, request.params["a_max"]

    a = multinav.run("paper-1", planner="straight")
    b = multinav.run("paper-1", planner=Swerve())
    assert [r.travel_time_s for r in a.robots] != [r.travel_time_s for r in b.robots]


def test_python_planner_error_propagates():
    class Broken:
        def plan(self, request):
            raise RuntimeError("boom")

    with pytest.raises(RuntimeError, match="boom"):
        multinav.run("head-on", planner=Broken())


def test_bad_input_raises_value_error_with_cli_message(tmp_path):
    with pytest.raises(
        ValueError, match=r"^nosuch: no such file, and not a built-in scene"
    ):
        multinav.run("nosuch")
    with pytest.raises(ValueError, match=r"^--preset fast: unknown preset"):
        multinav.run("crossing", preset="fast")
    with pytest.raises(ValueError, match=r"^--param nosuch_param: "):
        multinav.run("crossing", params={"nosuch_param": 1})
    with pytest.raises(ValueError, match="unknown planner|nosuch"):
        multinav.run("crossing", planner="nosuch")
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    with pytest.raises(ValueError, match=str(bad)):
        multinav.load_scene(bad)


def test_plot_png_and_svg(tmp_path):
    res = multinav.run("crossing", planner="pfm")
    png, svg = tmp_path / "p.png", tmp_path / "p.svg"
    res.plot(png=png, svg=svg, size=400)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in svg.read_bytes()[:500]


def test_gil_released_during_run():
    """Python keeps running while the C++ run works in another thread (the GIL is released)."""
    import threading
    import time

    scene = multinav.random_scene(robots=60, seed=2, arena_w=0, arena_h=0)
    took = {}

    def work():
        t0 = time.perf_counter()
        multinav.run(scene, planner="pfm", path_every=0)
        took["run"] = time.perf_counter() - t0

    t = threading.Thread(target=work)
    t.start()
    last = time.perf_counter()
    gap = 0.0
    while t.is_alive():
        now = time.perf_counter()
        gap = max(gap, now - last)
        last = now
    t.join()
    # Holding the GIL, the run would stop this loop for about its whole duration.
    assert took["run"] > 0.05
    assert gap < 0.5 * took["run"], (gap, took["run"])


def test_simulation_steps_to_the_run_result():
    sim = multinav.Simulation("paper-1", planner="pfm")
    times = []
    while not sim.done:
        sim.step()
        times.append(sim.time_s)
        assert sim.states.shape == (8, len(multinav.STATE_COLUMNS))
    assert times == sorted(times) and sim.intervals_run == len(times)
    assert len(sim.decisions) > 0
    stepped = sim.finish()
    whole = multinav.run("paper-1", planner="pfm")
    assert stepped.total_travel_time_s == whole.total_travel_time_s
    assert [r.travel_time_s for r in stepped.robots] == [
        r.travel_time_s for r in whole.robots
    ]
    with pytest.raises(ValueError, match="finished"):
        sim.step()


def test_simulation_with_python_planner_sees_contacts():
    sim = multinav.Simulation("head-on", planner=PyStraight(), strategy=1)
    while not sim.done and len(sim.contacts) == 0:
        sim.step()
    assert len(sim.contacts) > 0
    assert sim.finish().robot_contacts > 0


# Issue 29: every check the command line makes holds for the Python module too.


def _in_child(code):
    """Runs `code` in a fresh interpreter (a crash there fails this test, not the suite)."""
    import os
    import subprocess
    import sys

    env = dict(os.environ)
    return subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )


def test_simulation_refuses_reentrant_calls_from_its_planner():
    """Fault 2: finish() inside plan() killed the interpreter; step() there nested a step."""
    code = """
import multinav
class Reentrant:
    def __init__(self, call):
        self.call, self.sim, self.seen = call, None, []
    def plan(self, request):
        try:
            getattr(self.sim, self.call)()
        except RuntimeError as e:
            self.seen.append(str(e))
            raise
        return 0.0, request.params["a_max"]
for call in ("finish", "step"):
    p = Reentrant(call)
    sim = multinav.Simulation("head-on", planner=p, strategy=1)
    p.sim = sim
    try:
        while not sim.done:  # until the robots are close enough to ask the planner
            sim.step()
        print("no error")
    except RuntimeError as e:
        print("RuntimeError:", e)
    print("seen:", p.seen[:1])
"""
    r = _in_child(code)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert len(lines) == 4, r.stdout
    for call, (raised, seen) in zip(
        ("finish()", "step()"), zip(lines[0::2], lines[1::2])
    ):
        assert raised.startswith("RuntimeError: Simulation." + call), raised
        assert "while Simulation.step() is under way" in raised
        assert call in seen


def test_simulation_refuses_concurrent_calls():
    """Fault 3: finish() during another thread's step() aborted the interpreter."""
    code = """
import threading, multinav
inside, release = threading.Event(), threading.Event()
class Waits:
    def plan(self, request):
        inside.set()
        release.wait(30)
        return 0.0, request.params["a_max"]
sim = multinav.Simulation("head-on", planner=Waits(), strategy=1)
errors = []
def steps():
    while not sim.done:  # until the robots are close enough to ask the planner, and on
        sim.step()
t = threading.Thread(target=steps)
t.start()
assert inside.wait(30)
for name in ("finish", "step"):
    try:
        getattr(sim, name)()
        print(name, "no error")
    except RuntimeError as e:
        print(name, "RuntimeError:", e)
try:
    sim.states
    print("states no error")
except RuntimeError as e:
    print("states RuntimeError:", e)
release.set()
t.join()
while not sim.done:
    sim.step()
print("finished", sim.finish().end_time_s > 0)
"""
    r = _in_child(code)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert len(lines) == 4, r.stdout
    for line in lines[:3]:
        assert "RuntimeError: Simulation." in line, line
        assert "while Simulation.step() is under way" in line
    assert lines[3] == "finished True"


def test_run_applies_the_budgets():
    """Fault 4: run() applied no budget (path_every=1e-300 never returned)."""
    with pytest.raises(ValueError, match="path samples"):
        multinav.run("head-on", path_every=1e-300)
    slow = multinav.parse_scene(
        json.dumps(
            {
                "name": "slow",
                "arena": [19.95, 19.95],
                "params": {
                    "time_limit_s": 1e6,
                    "physics_hz": 1000,
                    "v_max": 1e-9,
                    "approach_min_speed": 1e-9,
                },
                "robots": [
                    {"id": 1, "start": [3, 5], "goal": [16, 5]},
                    {"id": 2, "start": [3, 15], "goal": [16, 15]},
                ],
            }
        )
    )
    with pytest.raises(ValueError, match="physics steps"):
        multinav.run(slow)
    with pytest.raises(ValueError, match="physics steps"):
        multinav.Simulation(slow)
    with pytest.raises(ValueError, match="memory"):
        multinav.run("crossing", max_memory=1 << 20)
    with pytest.raises(ValueError, match="physics steps"):
        multinav.run("crossing", max_steps=10)


def test_ctrl_c_stops_a_run_within_an_interval():
    """Fault 5: SIGINT during run() with a built-in planner was seen only when the run ended."""
    code = """
import os, signal, threading, time, multinav
scene = multinav.random_scene(robots=1, seed=1)
# 10^6 intervals of 0.1 s: over a minute uninterrupted (the decision bound wants max_memory).
params = {"time_limit_s": 1e5, "v_max": 1e-6, "approach_min_speed": 1e-6, "dt_s": 0.1}
t0 = time.monotonic()
threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
try:
    multinav.run(scene, planner="straight", params=params, path_every=0, max_memory=1 << 40)
    print("completed", time.monotonic() - t0)
except KeyboardInterrupt:
    print("interrupted", time.monotonic() - t0)
"""
    r = _in_child(code)
    assert r.returncode == 0, r.stderr
    what, seconds = r.stdout.split()
    # The run takes over a minute; the signal comes after one second.
    assert what == "interrupted", r.stdout
    assert float(seconds) < 10, r.stdout


def test_messages_name_the_parameter_and_survive_odd_bytes():
    """Fault 10: nan params gave the JSON library's text; invalid UTF-8 or a NUL, no message."""
    for bad in (float("nan"), float("inf")):
        with pytest.raises(
            ValueError, match=r"^params dt_s=(nan|inf): not a finite number"
        ):
            multinav.run("head-on", params={"dt_s": bad})
    with pytest.raises(ValueError, match=r"rounds.*out of range"):
        multinav.run("head-on", params={"rounds": 10**30})
    with pytest.raises(ValueError) as e:
        multinav.parse_scene(b'{"name": "\xff"}')
    assert "<string>" in str(e.value) and len(str(e.value)) > 20
    with pytest.raises(ValueError, match="NUL"):
        multinav.parse_scene("{}", source="a\0b")
    with pytest.raises(ValueError, match="NUL"):
        multinav.load_scene("crossing\0.json")


def test_outputs_are_checked_against_each_other_and_the_inputs(tmp_path):
    """Fault 14: plot(png=X, svg=X) left only the SVG; save_report() replaced the scene file."""
    scene = tmp_path / "s.json"
    multinav.load_scene("head-on").save(str(scene))
    before = scene.read_bytes()
    res = multinav.run(scene, box2d=False)
    with pytest.raises(ValueError, match="input scene"):
        res.save_report(scene)
    assert scene.read_bytes() == before
    x = tmp_path / "x"
    with pytest.raises(ValueError, match="both png and svg"):
        res.plot(png=x, svg=x)
    assert not x.exists()
    with pytest.raises(ValueError, match="input scene"):
        res.plot(png=scene)
    assert scene.read_bytes() == before
    fifo = tmp_path / "fifo"
    import os

    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="a FIFO"):
        res.save_report(fifo)
    res.save_report(tmp_path / "r.json")
    assert (
        json.loads((tmp_path / "r.json").read_text())["format"] == "multinav-report/1"
    )


# Issue 23: mixed fleets. Robot 2 is larger and slower than the fleet (the parameters' model).
MIXED_SCENE = {
    "name": "mixed",
    "arena": [19.95, 19.95],
    "robots": [
        {"id": 1, "start": [3, 4], "goal": [16, 4]},
        {"id": 2, "start": [3, 14], "goal": [16, 14], "radius_m": 1.2, "v_max": 0.2},
    ],
}
MODEL_FIELDS = ("radius_m", "v_max", "a_min", "a_max", "b_max")


def test_scene_robots_give_their_own_model_fields():
    scene = multinav.parse_scene(json.dumps(MIXED_SCENE))
    own = scene.robots
    assert [r["id"] for r in own] == scene.ids
    assert own[1]["start"] == (3, 14) and own[1]["goal"] == (16, 14)
    # What a robot sets, and None where it leaves the field to the parameters in force.
    assert own[1]["radius_m"] == 1.2 and own[1]["v_max"] == 0.2
    assert own[1]["a_max"] is None and all(own[0][f] is None for f in MODEL_FIELDS)
    # Resolved: the parameters in force (preset, scene, params=) under the robot's own fields.
    params = multinav.check_scene(scene, params={"a_max": 0.04})
    models = scene.models(params={"a_max": 0.04})
    assert models[0] == {f: params[f] for f in MODEL_FIELDS}
    assert models[1] == {**models[0], "radius_m": 1.2, "v_max": 0.2}


def test_results_states_and_requests_carry_each_robots_model():
    scene = multinav.parse_scene(json.dumps(MIXED_SCENE))
    models = scene.models()
    res = multinav.run(scene, planner="pfm", box2d=False)
    for robot, model in zip(res.robots, models):
        assert {f: getattr(robot, f) for f in MODEL_FIELDS} == model
    # The report lists a model field only where the robot's differs from params.
    report = json.loads(res.report_json())
    assert (
        report["robots"][1]["radius_m"] == 1.2 and "radius_m" not in report["robots"][0]
    )

    columns = [multinav.STATE_COLUMNS.index(f) for f in MODEL_FIELDS]
    seen = []

    class Recorder(PyStraight):
        def plan(self, request):
            seen.append(request.robots[:, columns].copy())
            return super().plan(request)

    sim = multinav.Simulation(scene, planner=Recorder(), box2d=False)
    expected = np.array([[m[f] for f in MODEL_FIELDS] for m in models])
    assert np.array_equal(sim.states[:, columns], expected)
    while not sim.done:
        sim.step()
        assert np.array_equal(sim.states[:, columns], expected)
    assert all(np.array_equal(rows, expected[: len(rows)]) for rows in seen)
    sim.finish()


def test_with_robot_model_is_checked_as_the_scene_file(tmp_path):
    good = tmp_path / "mixed.json"
    good.write_text(json.dumps(MIXED_SCENE))
    scene = multinav.load_scene(good)
    changed = scene.with_robot_model(1, radius_m=0.8, a_max=0.03)
    assert changed.robots[0]["radius_m"] == 0.8 and changed.robots[0]["a_max"] == 0.03
    assert scene.robots[0]["radius_m"] is None  # a new scene; the old one is as it was
    assert changed.with_robot_model(1, radius_m=None).robots[0]["radius_m"] is None
    assert multinav.run(changed, planner="pfm", box2d=False).robots[0].radius_m == 0.8

    # Each bad value gives the message the same key in the scene file gives.
    for field, value in [
        ("radius_m", 0),
        ("radius_m", 20),
        ("radius_m", 3.0),  # the arena's walls, d_min_m > 2 radius_m
        ("v_max", -1),
        ("a_min", 0.2),  # a_min <= a_max
        ("b_max", "hard"),
    ]:
        bad = json.loads(json.dumps(MIXED_SCENE))
        bad["robots"][1][field] = value
        good.write_text(json.dumps(bad))
        with pytest.raises(ValueError) as from_file:
            multinav.check_scene(str(good))
        with pytest.raises(ValueError) as from_python:
            scene.with_robot_model(2, **{field: value})
        assert str(from_python.value) == str(from_file.value), field
        assert "robot 2" in str(from_file.value) and field in str(from_file.value)
    with pytest.raises(ValueError, match="radius is not a field"):
        scene.with_robot_model(2, radius=1.0)
    with pytest.raises(ValueError, match="has no robot 9"):
        scene.with_robot_model(9, radius_m=1.0)
