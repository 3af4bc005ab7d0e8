"""A small study: pfm against straight on random scenes of 8 robots, Strategy 2, safe preset.

Prints one line per run and a summary, and plots travel time / straight-line time per scene with
matplotlib (Agg back end: no display needed) to study.png, and one run's paths to paths.png.
Run from the build tree:  PYTHONPATH=build/tools/python python3 tools/python/examples/study.py
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import multinav  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "study.png"
seeds = range(1, 11)
ratios = {"pfm": [], "straight": []}
for seed in seeds:
    scene = multinav.random_scene(robots=8, seed=seed)
    for planner in ratios:
        r = multinav.run(scene, planner=planner, strategy=2, preset="safe")
        ratios[planner].append(r.total_travel_time_s / r.straight_line_time_sum_s)
        print(
            f"seed {seed:2d} {planner:8s} collision_free={r.collision_free!s:5s} "
            f"reached={r.all_reached!s:5s} T/T_straight={ratios[planner][-1]:.3f} "
            f"contacts={r.robot_contacts}"
        )
for planner, values in ratios.items():
    print(
        f"{planner}: mean T/T_straight {sum(values) / len(values):.3f} over {len(values)} scenes"
    )

fig, ax = plt.subplots(figsize=(6, 3.5))
for planner, values in ratios.items():
    ax.plot(list(seeds), values, marker="o", label=planner)
ax.set_xlabel("scene seed")
ax.set_ylabel("T / straight-line T")
ax.set_title("8 robots, Strategy 2, safe preset")
ax.legend()
fig.tight_layout()
fig.savefig(out, dpi=120)

# One run's paths straight from the numpy arrays.
r = multinav.run(multinav.random_scene(robots=8, seed=1), planner="pfm")
fig, ax = plt.subplots(figsize=(4, 4))
for robot in r.robots:
    ax.plot(robot.path[:, 1], robot.path[:, 2], label=str(robot.id))
ax.set_aspect("equal")
fig.savefig(out.replace(".png", "") + "-paths.png", dpi=100)
print("wrote", out)
