"""Bad input arrives as lcnp.InputError with the file, the JSON path and the reason."""
import json

import pytest

import lcnp


def test_a_bad_scene_file_names_file_path_and_reason(tmp_path):
    doc = json.load(open(lcnp.asset_dir() + "/environments/peg-in-hole.json"))
    doc["objects"][0].pop("shape", None)
    doc["objects"][0]["polygon"] = {"outer": [[0, 0], [1, 0]]}  # two vertices
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(lcnp.InputError) as e:
        lcnp.Session(path)
    err = e.value
    assert isinstance(err, ValueError)
    assert err.file == str(path)
    assert err.json_path.startswith("/objects/0/polygon")
    assert err.reason
    assert err.file in str(err) and err.reason in str(err)


def test_a_bad_scene_dict_names_the_json_path():
    doc = json.load(open(lcnp.asset_dir() + "/environments/peg-in-hole.json"))
    doc["tasks"][0]["start"]["x"] = "left"
    s = lcnp.Session()
    with pytest.raises(lcnp.InputError) as e:
        s.load(doc)
    assert e.value.json_path == "/tasks/0/start/x"
    assert e.value.file == "<dict>"


def test_an_unknown_library_name_lists_the_library():
    with pytest.raises(lcnp.InputError) as e:
        lcnp.Session("no-such-scene")
    assert "peg-in-hole" in str(e.value)


def test_malformed_json_reports_line_and_column(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{"format": "lcnp-scene/1",\n  "name": }')
    with pytest.raises(lcnp.InputError) as e:
        lcnp.Session(str(path))
    assert e.value.file == str(path)
    assert "line 2" in str(e.value)


def test_values_without_a_json_form_are_refused():
    s = lcnp.Session("peg-in-hole")
    with pytest.raises(lcnp.InputError) as e:
        s.set_params({"seed": {1, 2}})
    assert e.value.json_path == "/seed"
