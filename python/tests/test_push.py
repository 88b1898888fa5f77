"""simulate_push and replay_push against the CLI's `lcnp push` and `lcnp replay-push`."""
import json
import math
import os

import pytest

import lcnp
from conftest import SHARED, cli_json

SQUARE = [[-0.0254, -0.0254], [0.0254, -0.0254], [0.0254, 0.0254], [-0.0254, 0.0254]]
BLOCK = [[0.05, 0.29], [0.4, 0.29], [0.4, 0.31], [0.05, 0.31]]


def scene_file(tmp_path):
    doc = {"format": "lcnp-scene/1", "name": "py-push", "workspace": [0, 0, 0.4572, 0.4572],
           "obstacles": [{"id": "block", "polygon": {"outer": BLOCK, "holes": []}}],
           "objects": [{"id": "sq", "polygon": {"outer": SQUARE, "holes": []}}],
           "tasks": [{"id": "t", "object": "sq", "start": {"x": 0.2, "y": 0.2, "theta_deg": 0},
                      "goal": {"x": 0.3, "y": 0.1, "theta_deg": 0}}]}
    p = tmp_path / "push.json"
    p.write_text(json.dumps(doc))
    return str(p)


@pytest.mark.parametrize("action", [(0.2, 0.15, 0.0, 0.03), (0.21, 0.15, 0.0, 0.2), (0.05, 0.05, 0.02, 0.0),
                                    (0.16, 0.19, 0.05, 0.02)])
def test_simulate_push_equals_the_cli(tmp_path, action):
    env = lcnp.PushEnvironment(SQUARE, obstacles=[BLOCK])
    r = lcnp.simulate_push(env, lcnp.Pose(0.2, 0.2, 0.0), lcnp.PushAction(*action))
    c = cli_json("push", scene_file(tmp_path), "--object", "sq", "--action", *map(str, action))
    assert r.contact == c["contact"]
    assert r.mode == c["mode"]
    assert r.slipped_off == c["slipped_off"]
    assert [r.after.x, r.after.y, r.after.theta_deg] == pytest.approx(c["pose_after"], abs=1e-9)
    assert len(r.collisions) == len(c["collisions"])


def test_a_centred_push_translates_and_the_block_stops_it():
    env = lcnp.PushEnvironment(SQUARE, obstacles=[BLOCK])
    free = lcnp.simulate_push(env, (0.2, 0.2, 0.0), lcnp.PushAction(0.2, 0.15, 0.0, 0.03))
    assert free.mode == "stick"
    assert free.after.y == pytest.approx(0.2 + 0.03 - (0.2 - 0.0254 - 0.15), abs=1e-5)
    assert free.after.x == pytest.approx(0.2, abs=1e-6)
    stopped = lcnp.simulate_push(env, (0.2, 0.2, 0.0), lcnp.PushAction(0.2, 0.15, 0.0, 0.2))
    assert stopped.after.y + 0.0254 <= 0.29 + 1e-6  # the top edge ends on the block's face
    assert stopped.collisions and stopped.collisions[0]["obstacle"] == "obstacle-0"


def test_steps_are_recorded_when_asked():
    env = lcnp.PushEnvironment("l-shape") if "l-shape" in lcnp.shapes() else lcnp.PushEnvironment(SQUARE)
    p = lcnp.PushParams()
    p.step = 0.001
    r = lcnp.simulate_push(env, (0.2, 0.2, 0.0), lcnp.PushAction(0.2, 0.1, 0.0, 0.15), p, record_steps=True)
    assert r.contact
    assert len(r.steps) > 10
    pose, tip, mode = r.steps[-1]
    assert (pose.x, pose.y, pose.theta) == pytest.approx((r.after.x, r.after.y, r.after.theta), abs=1e-9)
    assert lcnp.simulate_push(env, (0.2, 0.2, 0.0), lcnp.PushAction(0.2, 0.1, 0.0, 0.15), p).steps == []


def test_bad_polygons_and_support_names_raise_input_error():
    with pytest.raises(lcnp.InputError) as e:
        lcnp.PushEnvironment([[0, 0], [1, 0]])
    assert e.value.json_path.startswith("/object")
    p = lcnp.PushParams()
    with pytest.raises(lcnp.InputError):
        p.support = "sand"


def mit_files():
    d = os.path.join(SHARED, "data", "mit-push", "train")
    if not SHARED or not os.path.isdir(d):
        return []
    return sorted(os.path.join(d, f) for f in os.listdir(d) if f.endswith(".json") and "summary" not in f)


def test_replay_push_equals_the_cli():
    files = mit_files()
    if not files:
        pytest.skip("no recorded pushes in LCNP_SHARED_DIR/data/mit-push/train")
    r = lcnp.replay_push(files[0])
    c = cli_json("replay-push", files[0])
    for k in ("final_position_error_mm", "final_angle_error_deg", "push_distance_mm", "mean_position_error_mm"):
        assert r[k] == pytest.approx(c[k], rel=1e-9, abs=1e-12), k
    assert r["predicted_final_pose"] == pytest.approx(c["predicted_final_pose"], abs=1e-12)
    assert r["simulated_mode"] == c["simulated_mode"]
