"""tangle from Python: plan a robot moving an object through narrow passages, and check the plan.

    import tangle
    task = tangle.load("takeout")            # a bundled problem, or a problem file's path
    result = tangle.plan(task, seed=1)       # both levels; validated before it counts
    if result.success:
        result.plan.save("takeout.json")
        print(result.plan.times.shape, result.plan.q.shape)   # numpy arrays
    print(tangle.validate(task, result.plan)["valid"])

Errors in files or arguments raise tangle.InputError (a ValueError) with the message the
command line prints. The compiled part is tangle._tangle (pybind11); docs: python/README.md.
"""
from ._tangle import Action, AttemptKind, Cause, InputError, Plan, PlanResult, ReplanResult, Task, load, load_plan, object_path, plan, replan, settings_table, validate

__all__ = ["Action", "AttemptKind", "Cause", "InputError", "Plan", "PlanResult", "ReplanResult", "Task", "load", "load_plan", "object_path", "plan", "replan", "settings_table", "validate"]
