"""lcnp.Session: loading by name, path and dict, editing, the C-space as a NumPy view, plan, step,
run, pause, cancel, reset, parameters and snapshots."""
import gc
import json
import os
import threading
import time

import numpy as np
import pytest

import lcnp


def test_load_by_name_path_and_dict_selects_the_first_task():
    by_name = lcnp.Session("peg-in-hole")
    path = os.path.join(lcnp.asset_dir(), "environments", "peg-in-hole.json")
    by_path = lcnp.Session(path)
    with open(path) as f:
        doc = json.load(f)
    by_dict = lcnp.Session()
    by_dict.load(doc)
    tasks = [s.snapshot()["task_id"] for s in (by_name, by_path, by_dict)]
    assert tasks[0] == doc["tasks"][0]["id"]
    assert tasks == [tasks[0]] * 3
    assert by_dict.snapshot()["scene"]["name"] == "peg-in-hole"


def test_cspace_is_a_zero_copy_read_only_view_that_outlives_the_session():
    s = lcnp.Session("peg-in-hole")
    assert s.cspace is None
    grid = s.build_cspace()
    a = np.asarray(grid)
    assert a.shape == (grid.nt, grid.ny, grid.nx) == grid.shape
    assert a.dtype == np.uint8
    assert a.ctypes.data == grid.data_address  # the grid's own storage, not a copy
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0, 0] = 1
    assert int(a.sum()) == grid.occupied_count > 0
    # the border walls occupy the first row of every slice; the middle of the table is free at θ = 0
    assert a[:, 0, :].all()
    start = s.snapshot()["task"]["start"]
    i, j, k = grid.cell_of((start["x"], start["y"], np.radians(start["theta_deg"])))
    assert a[k, j, i] == 0
    assert s.snapshot()["cspace"]["occupied"] == grid.occupied_count
    count = grid.occupied_count
    del s, grid
    gc.collect()
    assert int(a.sum()) == count  # still readable: the view keeps the grid alive


def test_an_added_obstacle_occupies_more_cells_and_removing_it_restores_them():
    s = lcnp.Session("peg-in-hole")
    before = s.build_cspace().occupied_count
    s.add_obstacle("box", polygon=[[0.05, 0.05], [0.1, 0.05], [0.1, 0.1], [0.05, 0.1]])
    with_box = s.build_cspace().occupied_count
    assert with_box > before
    s.move_obstacle("box", 0.01, 0.0)
    assert any(o["id"] == "box" for o in s.snapshot()["scene"]["obstacles"])
    s.remove_obstacle("box")
    assert s.build_cspace().occupied_count == before


def test_plan_step_run_reach_the_goal_and_the_trail_follows():
    s = lcnp.Session("peg-in-hole")
    s.set_param("seed", 1)
    p = s.plan()
    assert p["found"], p["reason"]
    assert len(p["waypoints"]) >= 2
    rec = s.step()
    assert rec["cycle"] == 0 or rec["cycle"] == 1
    m = s.run()
    assert m["finished"]
    assert m["success"], m["failure"]
    trail = s.trail()
    goal = s.snapshot()["task"]["goal"]
    assert len(trail) == len(s.run_log()) + 1 > 2  # the start, then one pose per cycle
    assert abs(trail[-1].x - goal["x"]) < 0.02 and abs(trail[-1].y - goal["y"]) < 0.02
    assert s.snapshot()["status"] == "succeeded"


def test_the_same_seed_gives_the_same_run_as_the_cli(tmp_path):
    from conftest import cli_json
    s = lcnp.Session("peg-in-hole")
    s.set_param("seed", 3)
    m = s.run()
    c = cli_json("run", "peg-in-hole", "--seed", "3")
    cm = c.get("metrics", c)
    assert m["success"] == cm["success"]
    assert m["steps"] == cm["steps"]
    assert m["pusher_distance"] == pytest.approx(cm["pusher_distance"], rel=1e-9)


def test_reset_starts_again_from_the_start():
    s = lcnp.Session("peg-in-hole")
    s.step()
    s.step()
    assert len(s.run_log()) == 2
    s.reset()
    assert s.snapshot()["run"] is None
    assert s.run_log() == []
    s.step()
    assert len(s.run_log()) == 1


def test_params_round_trip_and_bad_values_raise_input_error():
    s = lcnp.Session("peg-in-hole")
    names = [p["name"] for p in lcnp.Session.param_specs()]
    assert "seed" in names and "push_length" in names
    s.set_params({"seed": 7, "push_length": 0.015})
    assert s.params["seed"] == 7 and s.params["push_length"] == pytest.approx(0.015)
    with pytest.raises(lcnp.InputError) as e:
        s.set_param("push_length", "long")
    assert e.value.json_path == "/push_length"
    assert e.value.reason
    with pytest.raises(lcnp.InputError) as e:
        s.set_param("no_such_parameter", 1)
    assert "no_such_parameter" in e.value.json_path + e.value.reason


def test_pause_from_another_thread_stops_the_run_and_run_continues_it():
    s = lcnp.Session("peg-in-hole")
    s.build_cspace()
    s.plan()
    s.step()  # controllers learned, the run set up
    t = threading.Timer(0.05, s.pause)
    t.start()
    m = s.run()
    t.join()
    snap = s.snapshot()
    if not m["finished"]:
        assert snap["status"] == "paused"
        m = s.run()
    assert m["finished"]


def test_cancel_from_another_thread_stops_a_long_build():
    s = lcnp.Session("peg-in-hole")
    s.set_params({"grid_nx": 320, "grid_ny": 320, "grid_nt": 640})  # ~0.2 s of work uncancelled (just under the 64 Mi-cell cap)
    t = threading.Timer(0.02, s.cancel)
    t.start()
    with pytest.raises(lcnp.Cancelled):
        s.build_cspace()  # had it run to the end, it would have returned the grid
    t.join()
    assert s.cspace is None
    assert "cancelled" in s.snapshot(False)["message"]
    s.wait_idle()  # the worker may still be finishing the job's bookkeeping
    assert not s.busy
    s.set_params({"grid_nx": 64, "grid_ny": 64, "grid_nt": 36})
    assert s.build_cspace().shape == (36, 64, 64)  # the session goes on


def test_ctrl_c_during_a_long_call_raises_keyboard_interrupt_and_cancels():
    import _thread
    s = lcnp.Session("peg-in-hole")
    s.build_cspace()
    # Python threads run while the call waits (the GIL is released): this one presses Ctrl-C.
    threading.Timer(0.1, _thread.interrupt_main).start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        for seed in range(1, 200):
            s.set_param("seed", seed)
            s.reset()
            s.run()
    assert time.monotonic() - t0 < 60
    s.wait_idle()
    assert not s.busy


def test_execute_speaks_the_web_commands():
    s = lcnp.Session("peg-in-hole")
    r = s.execute({"cmd": "plan"})
    assert r["ok"] and r["found"]
    with pytest.raises(lcnp.InputError) as e:
        s.execute({"cmd": "fly"})
    assert e.value.json_path == "/cmd"


def test_run_log_written_and_read_back(tmp_path):
    s = lcnp.Session("peg-in-hole")
    s.run()
    path = str(tmp_path / "run.jsonl")
    s.save_run_log(path)
    back = lcnp.read_run_log(path)
    log = s.run_log()
    assert len(back) == len(log) > 1
    for a, b in zip(back, log):
        assert (a["cycle"], a["segment"], a["cell"], a["context"], a["outcome"]) == \
            (b["cycle"], b["segment"], b["cell"], b["context"], b["outcome"])
        assert a["sensed"]["x"] == pytest.approx(b["sensed"]["x"], abs=1e-9)
    assert back[-1]["outcome"] in ("success", "fail", "stuck")
