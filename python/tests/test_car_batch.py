"""The car planner, `bench tasks` as rows (equal to the CLI's results.csv), and cancel tokens."""
import threading

import pytest

import lcnp
from conftest import run_cli


def test_run_car_parks_and_a_session_in_the_car_domain_agrees():
    r = lcnp.run_car("parallel-park", {"seed": 1})
    assert r["success"], r.get("reason")
    assert r["path_length"] > 0
    s = lcnp.Session("parallel-park")
    assert s.snapshot()["domain"] == "car"
    with pytest.raises(lcnp.InputError):
        s.plan()  # the pushing calls are input errors in the car domain
    assert s.run_car()["success"]


def test_a_cancelled_token_stops_the_car_planner():
    t = lcnp.CancelToken()
    t.cancel()
    with pytest.raises(lcnp.Cancelled):
        lcnp.run_car("parallel-park", cancel=t)


def test_run_car_rejects_unknown_options():
    with pytest.raises(lcnp.InputError) as e:
        lcnp.run_car("parallel-park", {"speed": 3})
    assert e.value.json_path == "/options/speed"


def test_bench_tasks_rows_equal_the_cli_results_csv(tmp_path):
    rows = lcnp.bench_tasks(tasks="peg-in-hole/insert", seeds=2, jobs=2)
    assert len(rows) == 4  # one task x 2 seeds x 2 methods
    assert {r["method"] for r in rows} == {"lcnp", "free_space"}
    assert [r["index"] for r in rows] == sorted(r["index"] for r in rows)
    code, _, err = run_cli("bench", "tasks", "--tasks", "peg-in-hole/insert", "--seeds", "2", "--jobs", "2", "--quiet",
                           "--out", str(tmp_path))
    assert code == 0, err
    cli_rows = lcnp.read_results_csv(str(tmp_path / "results.csv"))
    keys = ("index", "scene", "task", "method", "seed", "success", "pushes", "contexts", "replans")
    assert [tuple(r[k] for k in keys) for r in rows] == [tuple(r[k] for k in keys) for r in cli_rows]
    for a, b in zip(rows, cli_rows):
        assert a["pusher_distance_m"] == pytest.approx(b["pusher_distance_m"], rel=1e-5)
    summary = lcnp.summarize_rows(rows)
    assert summary["methods"]["lcnp"]["runs"] == 2


def test_bench_tasks_bad_glob_is_an_input_error():
    with pytest.raises(lcnp.InputError) as e:
        lcnp.bench_tasks(tasks="no-such-task-*")
    assert "no task matches" in e.value.reason


def test_a_token_cancelled_from_another_thread_ends_the_batch_early():
    t = lcnp.CancelToken()
    threading.Timer(0.3, t.cancel).start()
    rows = lcnp.bench_tasks(tasks="*", seeds=50, jobs=1, cancel=t)
    assert t.cancelled
    planned = len(lcnp.environments()) * 50 * 2
    assert len(rows) < planned
