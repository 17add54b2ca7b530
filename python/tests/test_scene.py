# scene(): from a name, a file, a model and a dict; inspected as `check
# --json`; edited through the scene format and the loader.
import json
import os

import pytest

import shadediff as sd


def test_a_builtin_scene_is_what_check_json_says(cli):
    s = sd.scene("teapot")
    assert s.name == "teapot" and s.file == "builtin:teapot.json"
    assert s.check() == json.loads(cli("check", "teapot", "--json").stdout)
    assert [m["name"] for m in s.materials][1:] == ["porcelain", "table"]
    assert [o["name"] for o in s.objects] == ["teapot", "table"]
    assert len(s.lights) == 3 and s.lights[0]["type"] == "point"
    assert s.camera["fov_y_deg"] == 38
    assert "teapot" in sd.builtin_scenes()


def test_files_models_and_dicts_load(repo, tmp_path):
    path = os.path.join(repo, "scenes", "sphere-point.json")
    by_file = sd.scene(path)
    assert by_file.fingerprint == sd.scene("sphere-point").fingerprint
    model = sd.scene(os.path.join(repo, "models", "spot.obj"))
    assert model.objects[0]["name"] == "spot" and model.triangles > 1000
    assert model.to_dict()["lights"] == "rig"
    from_dict = sd.scene(by_file.to_dict())
    assert from_dict.fingerprint == by_file.fingerprint
    assert json.loads(by_file.to_json()) == by_file.to_dict()


def test_edits_go_through_the_loader():
    s = sd.scene("teapot")
    before = s.triangles
    s.set_object("teapot", tessellation=2)
    assert s.objects[0]["triangles"] == 64 * 2 * 2 and s.triangles < before
    s.set_material("porcelain", ns=5)
    assert [m["ns"] for m in s.materials if m["name"] == "porcelain"] == [5]
    s.set_light(0, position=[1, 2, 3])
    assert s.lights[0]["position"] == [1, 2, 3]
    assert s.edited and s.to_dict()["objects"][0]["tessellation"] == 2
    # A bad edit is bad input, as in a file, and leaves the scene as it was.
    fingerprint = s.fingerprint
    with pytest.raises(sd.Error) as e:
        s.set_material("porcelain", ns=-1)
    assert e.value.code == 4 and "/materials/porcelain/ns" in str(e.value)
    assert s.fingerprint == fingerprint
    with pytest.raises(sd.Error) as e:
        s.set_object("kettle", tessellation=2)
    assert e.value.code == 64 and "teapot, table" in str(e.value)


def test_an_edit_changes_the_render():
    s = sd.scene("sphere-point")
    a = sd.render(s, renderer="raster", size=(32, 32)).colour.copy()
    s.set_material(s.to_dict()["objects"][0].get("material", "default"), ns=2)
    b = sd.render(s, renderer="raster", size=(32, 32)).colour
    assert (abs(a - b)).max() > 0.01


def test_rig_lights_become_numbers_when_edited(repo):
    s = sd.scene(os.path.join(repo, "models", "spot.obj"))
    lights = s.lights
    s.set_light(0, intensity=2.0)
    assert isinstance(s.to_dict()["lights"], list)
    assert len(s.lights) == len(lights)
    assert s.lights[1] == lights[1]


def test_bad_scenes_raise_the_cli_errors(tmp_path):
    with pytest.raises(sd.Error) as e:
        sd.scene("no-such-scene")
    assert e.value.code == 4 and "built-in: " in str(e.value)
    bad = tmp_path / "bad.json"
    bad.write_text('{"version": 1, "objects": [{"type": "sphere", "radius": -1}]}')
    with pytest.raises(sd.Error) as e:
        sd.scene(str(bad))
    assert e.value.code == 4 and e.value.file == str(bad) and e.value.line == 1
    with pytest.raises(sd.Error) as e:
        sd.scene({"version": 1, "objects": [{"type": "sphere", "radius": "big"}]})
    assert e.value.code == 4 and "/objects/0/radius" in str(e.value)
    with pytest.raises(sd.Error) as e:
        sd.scene("teapot", tessellation=0)
    assert e.value.code == 64
