"""The Python module: load, plan, validate, arrays, files, errors, determinism, the GIL."""
import json
import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import tangle

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))


@pytest.fixture(scope="module")
def takeout():
    return tangle.load("takeout")


def test_load_names_the_task(takeout):
    assert takeout.name == "takeout"
    assert takeout.robot == "pr2_dual_arm"
    assert takeout.grasp_count == 24
    assert takeout.roadmap_vertices > 0
    assert len(takeout.variables) == 17
    assert takeout.start.shape == (7,)
    assert abs(np.linalg.norm(takeout.start[3:]) - 1.0) < 1e-9
    # A problem file's path works as well as a name, and so does a class-qualified name.
    by_file = tangle.load(os.path.join(SOURCE, "problems", "ring_card", "takeout.yaml"))
    assert by_file.name == "takeout"
    assert tangle.load("ring_card/flip_reinsert").name == "flip_reinsert"


def test_a_plan_validates_and_reads_as_arrays(takeout, tmp_path):
    result = tangle.plan(takeout, seed=1)
    assert result.success, result.reason
    assert result.valid
    p = result.plan
    n = p.waypoint_count
    assert p.times.shape == (n,)
    assert p.q.shape == (n, len(p.variables))
    assert p.object.shape == (n, 7)
    assert np.all(np.diff(p.times) >= -1e-12), "times never go back"
    assert abs(p.times[-1] - p.duration) < 1e-9
    # The object ends at the goal, and starts at the start.
    assert np.linalg.norm(p.object[0, :3] - takeout.start[:3]) < 1e-3
    assert np.linalg.norm(p.object[-1, :3] - takeout.goal[:3]) < 1e-3
    assert p.stats["grasps"] >= 1
    assert set(p.segment_kinds) >= {"transit", "grasp", "transfer", "release"}
    # The validator agrees, from the file too.
    report = tangle.validate(takeout, p)
    assert report["valid"], report["violations"][:3]
    assert report["states_checked"] > n
    out = tmp_path / "takeout.json"
    p.save(str(out))
    back = tangle.load_plan(str(out))
    assert back.waypoint_count == n
    from_file = tangle.validate(takeout, out)  # a path: the validator reads the file itself
    assert from_file["valid"] and from_file["states_checked"] == report["states_checked"]
    assert np.array_equal(back.q, p.q)
    assert json.loads(p.to_json())["format"] == "tangle-plan"
    trajectory = json.loads(p.joint_trajectory([v for v in p.variables if v.startswith("r_")]))
    assert len(trajectory["points"]) > 0
    assert all(len(pt["accelerations"]) == len(trajectory["joint_names"]) for pt in trajectory["points"])


def test_the_attempts_say_why_grasps_were_not_taken(takeout):
    result = tangle.plan(takeout, seed=1)
    assert result.success, result.reason
    attempts = result.attempts
    kinds = {a["kind"] for a in attempts}
    assert {tangle.AttemptKind.follow, tangle.AttemptKind.take_over, tangle.AttemptKind.finish} <= kinds
    # The take-overs that worked and were kept are the plan's grasps: as many, in its order
    # among them (a failed or backtracked one says why, or was left for an earlier choice).
    taken = [a for a in attempts if a["kind"] == tangle.AttemptKind.take_over and a["ok"]]
    sequence = result.plan.stats["grasp_sequence"]
    assert len(taken) >= len(sequence)
    names = [f'{a["arm"]}:{a["grasp"]}@{a["at"]}' for a in taken]
    it = iter(names)
    assert all(step in it for step in sequence), (sequence, names)
    for a in attempts:
        if a["kind"] == tangle.AttemptKind.take_over and not a["ok"]:
            assert a["reason"] and isinstance(a["cause"], tangle.Cause), a
        if a["kind"] == tangle.AttemptKind.follow and a["reach"] == a["at"]:
            assert a["reason"] and isinstance(a["cause"], tangle.Cause), a  # why a grasp cannot even hold the object there
        if a["cause"] == tangle.Cause.collision:
            assert len(a["bodies"]) == 2 and all(a["bodies"]), a  # the two bodies in contact, by name
    assert any(a["kind"] == tangle.AttemptKind.follow and not a["ok"] for a in attempts)
    assert any(a["cause"] == tangle.Cause.unreachable for a in attempts)
    text = result.explain()
    assert "takes over" in text and "follows 24 grasps" in text, text[:500]


def test_the_timing_keeps_to_the_limits_and_velocities_are_continuous(takeout):
    result = tangle.plan(takeout, seed=1)
    assert result.valid, result.reason
    p = result.plan
    report = tangle.validate(takeout, p)
    assert 0.1 < report["max_velocity_ratio"] <= 1.0 + 1e-9
    assert 0.1 < report["max_acceleration_ratio"] <= 1.0 + 1e-9
    # At rest where it starts and ends, moving between; most segments move through their
    # waypoints without stopping.
    assert np.all(p.qd[0] == 0) and np.all(p.qd[-1] == 0)
    assert np.max(np.abs(p.qd)) > 0.1
    assert p.stats["stopping_segments"] < len(p.segment_kinds) / 2
    # Half the velocity limits: slower, and at most half of them.
    half = tangle.plan(takeout, seed=1, velocity_scale=0.5)
    assert half.valid and half.plan.duration > p.duration
    assert tangle.validate(takeout, half.plan)["max_velocity_ratio"] <= 0.5 + 1e-6
    # The timing before: no velocities given (zeros), velocities jump.
    before = tangle.plan(takeout, seed=1, timing="velocity_only", velocity_scale=0.5)
    assert before.valid and np.all(before.plan.qd == 0)
    with pytest.raises(ValueError, match="timing"):
        tangle.plan(takeout, timing="fast")
    with pytest.raises(ValueError, match="velocity_scale"):
        tangle.plan(takeout, velocity_scale=1.5)


def test_a_broken_plan_is_rejected(takeout, tmp_path):
    text = json.loads(tangle.plan(takeout, seed=2).plan.to_json())
    text["segments"][-1]["waypoints"][-1]["object"]["position"][1] += 0.02  # the goal 2 cm off
    path = tmp_path / "broken.json"
    path.write_text(json.dumps(text))
    report = tangle.validate(takeout, tangle.load_plan(str(path)))
    assert not report["valid"]
    assert any(v["kind"] == "goal" for v in report["violations"])
    assert any(v["kind"] == "goal" for v in tangle.validate(takeout, str(path))["violations"])


def test_the_same_seed_gives_the_same_plan(takeout):
    a = tangle.plan(takeout, seed=3).plan
    b = tangle.plan(takeout, seed=3).plan
    assert np.array_equal(a.q, b.q)
    assert np.array_equal(a.object, b.object)
    assert np.array_equal(a.times, b.times)


def test_the_plan_is_the_same_on_any_number_of_threads(takeout):
    one = tangle.plan(takeout, seed=3, threads=1).plan
    three = tangle.plan(takeout, seed=3, threads=3).plan
    assert one.stats["threads"] == 1 and three.stats["threads"] == 3
    assert np.array_equal(one.q, three.q)
    assert np.array_equal(one.object, three.object)
    assert one.stats["ik_calls"] == three.stats["ik_calls"]


def test_plans_from_two_threads_at_once_are_the_plans_of_one(takeout):
    # OMPL seeds every planner from one generator per process: plans at once wait for each
    # other (documented), so each is the plan its seed gives alone.
    alone = tangle.plan(takeout, seed=3).plan
    out = [None, None]

    def run(i):
        out[i] = tangle.plan(takeout, seed=3).plan

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for p in out:
        assert np.array_equal(p.q, alone.q)
        assert np.array_equal(p.times, alone.times)


def test_level_one_alone(takeout):
    path = tangle.object_path(takeout, seed=1)
    assert path.shape[1] == 7 and path.shape[0] > 10
    assert np.linalg.norm(path[0, :3] - takeout.start[:3]) < 1e-6
    assert np.linalg.norm(path[-1, :3] - takeout.goal[:3]) < 1e-6


def test_a_changed_fixture_is_revalidated_with_a_warning():
    scene = os.path.join(SOURCE, "problems", "ring_card", "changed", "stand_short_5.yaml")
    with pytest.warns(UserWarning, match="revalidated in memory"):
        task = tangle.load("takeout", scene=scene)
    path = tangle.object_path(task, seed=1)
    assert path.shape[1] == 7 and path.shape[0] > 10


def test_a_class_on_the_search_path_is_found_by_name(tmp_path, monkeypatch):
    import shutil
    copy = tmp_path / "my_keys"
    shutil.copytree(os.path.join(SOURCE, "problems", "keychain"), copy)
    manifest = (copy / "manifest.yaml").read_text().replace("name: keychain", "name: my_keys")
    (copy / "manifest.yaml").write_text(manifest)
    monkeypatch.setenv("TANGLE_PROBLEM_PATH", str(tmp_path))
    task = tangle.load("my_keys/take_off")
    assert task.name == "take_off"
    with pytest.raises(tangle.InputError, match="my_keys/take_off"):
        tangle.load("take_off")  # the bundled keychain has one too


def test_bad_input_is_an_input_error_with_the_command_lines_message(tmp_path):
    with pytest.raises(tangle.InputError, match="no_such_problem"):
        tangle.load("no_such_problem")
    broken = tmp_path / "broken.yaml"
    broken.write_text("format: tangle-problem\nversion: 1\nname: x\nscene: nowhere.yaml\nstart: a\ngoal: b\n")
    with pytest.raises(tangle.InputError, match="nowhere.yaml"):
        tangle.load(str(broken))
    assert issubclass(tangle.InputError, ValueError)
    task = tangle.load("change_hole")
    with pytest.raises(tangle.InputError, match="strategy"):
        tangle.plan(task, strategy="fastest")
    with pytest.raises(tangle.InputError, match="time_limit"):
        tangle.plan(task, time_limit=float("nan"))
    with pytest.raises(tangle.InputError, match="threads"):
        tangle.plan(task, threads=-1)
    with pytest.raises(tangle.InputError, match="grow_time"):
        tangle.plan(task, grow_time=float("inf"))
    with pytest.raises(tangle.InputError, match="resolution"):
        tangle.validate(task, tangle.plan(task, seed=1).plan, resolution=-1.0)
    with pytest.raises(tangle.InputError):
        tangle.load_plan(str(tmp_path / "no_such_plan.json"))
    with pytest.raises(tangle.InputError, match="is a folder"):
        tangle.load_plan(str(tmp_path))
    # Saving over a file that is not a plan (a problem file named by mistake) is refused.
    problem_copy = tmp_path / "problem.yaml"
    problem_copy.write_text(broken.read_text())
    with pytest.raises(tangle.InputError, match="not a tangle plan file"):
        tangle.plan(task, seed=1).plan.save(str(problem_copy))
    assert problem_copy.read_text() == broken.read_text()
    with pytest.raises(tangle.InputError, match="max_depth"):
        tangle.plan(task, settings={"grasp_generation.squeeze": 0.005})


def test_settings_by_name_reach_the_planner_and_are_checked(takeout):
    table = tangle.settings_table()
    names = {f["name"]: f for f in table}
    assert names["follow.resolution"]["default"] == 0.003 and names["follow.resolution"]["unit"] == "m"
    assert all(f["lower"] <= f["default"] <= f["upper"] and f["doc"] for f in table)
    assert "scales.sigma_position" in {f["name"] for f in tangle.settings_table("build")}
    plain = tangle.plan(takeout, seed=1).plan
    defaults = tangle.plan(takeout, seed=1, settings={"follow.resolution": 0.003}).plan
    finer = tangle.plan(takeout, seed=1, settings={"follow.resolution": 0.001, "arm.straight_step": 0.001})
    assert np.array_equal(plain.q, defaults.q)
    assert finer.success and finer.plan.q.shape != plain.q.shape
    with pytest.raises(tangle.InputError, match="follow.resolution"):
        tangle.plan(takeout, settings={"follow.resolution": 7.0})
    with pytest.raises(tangle.InputError, match="no_such_setting"):
        tangle.plan(takeout, settings={"no_such_setting": 1.0})
    with pytest.raises(tangle.InputError, match="which"):
        tangle.settings_table("everything")


def test_planning_releases_the_gil(takeout):
    # A Python thread keeps counting while another plans: the planner does not hold the GIL.
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    result = tangle.plan(takeout, seed=1)
    stop.set()
    t.join()
    assert result.success
    assert len(ticks) > 10, "the counting thread was starved while planning"


def test_the_example_writes_its_figure(tmp_path):
    png = tmp_path / "takeout.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    out = subprocess.run([sys.executable, os.path.join(SOURCE, "python", "examples", "plan_takeout.py"), "-o", str(png)],
                         env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert png.stat().st_size > 10000
    assert "valid" in out.stdout


def test_a_one_armed_robot_puts_the_ring_down_to_change_grasps():
    one_arm = tangle.load("takeout", robot="pr2_one_arm")
    assert one_arm.robot == "pr2_one_arm"
    result = tangle.plan(one_arm, seed=6)  # one arm plans TakeOut for some seeds only (docs/benchmarks.md)
    assert result.valid, result.reason
    assert result.plan.stats["put_downs"] >= 1
    assert result.plan.stats["grasp_switches"] == result.plan.stats["put_downs"]
    with pytest.raises(tangle.InputError, match="put_downs"):
        tangle.plan(one_arm, put_downs=-1)
    with pytest.raises(tangle.InputError, match="more_grasp_rounds"):
        tangle.plan(one_arm, more_grasp_rounds=99)
    # Without putting it down one arm cannot change grasps, and says so without waiting (the
    # file's grasps and one generated batch show it, in a third of the work).
    without = tangle.plan(one_arm, seed=6, put_downs=0, more_grasp_rounds=1)
    assert not without.success
    assert without.status == "no_grasp_sequence", without.reason


def test_replanning_from_half_time_goes_on_from_where_the_robot_is(takeout):
    first = tangle.plan(takeout, seed=1).plan
    at = first.duration / 2
    r = tangle.replan(takeout, first, at=at, seed=1)
    assert r.success, r.reason
    assert r.cut_time <= at
    cut = np.where(np.abs(first.times - r.cut_time) < 1e-12)[0][0]
    assert np.array_equal(r.rest.q[0], first.q[cut])
    assert np.allclose(r.rest.object[0], first.object[cut])
    assert r.rest.times[0] == 0
    assert tangle.validate(takeout, r.stitched)["valid"]
    with pytest.raises(ValueError, match="not within the plan"):
        tangle.replan(takeout, first, at=first.duration + 1)
