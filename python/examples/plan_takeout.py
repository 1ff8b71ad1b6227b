#!/usr/bin/env python3
"""Plans TakeOut (the ring off the card, onto the table) with the PR2-like robot, checks the
plan with the validator, and plots each arm's joint trajectories and the ring's path to a PNG.

    PYTHONPATH=build/python python3 python/examples/plan_takeout.py -o takeout.png [--seed 1]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import tangle  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-o", "--output", default="takeout.png", help="the figure (PNG)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--problem", default="takeout", help="a bundled problem's name or a problem file")
    args = parser.parse_args()

    task = tangle.load(args.problem)
    result = tangle.plan(task, seed=args.seed)
    if not result.success:
        raise SystemExit(f"{task.name}: no plan ({result.status}): {result.reason}")
    plan = result.plan
    report = tangle.validate(task, plan)
    print(f"{task.name}: {plan.stats['grasps']} grasps, {plan.duration:.1f} s of motion, "
          f"{'valid' if report['valid'] else 'INVALID'} ({report['states_checked']} states checked)")

    t, q, ring = plan.times, plan.q, plan.object
    fig = plt.figure(figsize=(13, 8))
    for row, side in enumerate(("r_", "l_")):
        ax = fig.add_subplot(2, 2, 1 + 2 * row)
        for k, name in enumerate(plan.variables):
            if name.startswith(side) and "finger" not in name:
                ax.plot(t, q[:, k], label=name[2:].replace("_joint", ""))
        ax.set_title(("right" if side == "r_" else "left") + " arm")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("joint [rad]")
        ax.legend(fontsize=7, loc="upper right")
    ax = fig.add_subplot(1, 2, 2, projection="3d")
    ax.plot(ring[:, 0], ring[:, 1], ring[:, 2], color="tab:orange")
    ax.scatter(*ring[0, :3], color="tab:green", label="start")
    ax.scatter(*ring[-1, :3], color="tab:red", label="goal")
    ax.set_title("the ring's path (world, m)")
    ax.set_box_aspect(np.ptp(ring[:, :3], axis=0) + 1e-3)
    ax.legend()
    fig.suptitle(f"tangle: {task.name}, seed {args.seed}, {plan.stats['grasps']} grasps")
    fig.tight_layout()
    fig.savefig(args.output, dpi=100)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
