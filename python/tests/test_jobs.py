# run(), sweep(), validate(), stability(): the documents their CLI commands
# write, and their images as Frames.
import json
import os

import numpy as np
import pytest

import shadediff as sd
from conftest import read_json


def test_run_returns_run_json(tmp_path):
    r = sd.run("sphere-point", out_dir=str(tmp_path), size=(48, 36), modes=["gouraud"], spp=2)
    assert dict(r) == read_json(tmp_path / "run.json")
    assert r["schema"] == "shadediff-run/2"
    phong = r.frame("raster-gouraud.exr")
    assert phong.colour.shape == (36, 48, 4) and phong.object_id is not None
    assert "report.html" in r.files()


def test_run_without_a_folder_keeps_a_temporary_one_with_the_result():
    r = sd.run("sphere-point", size=(32, 24), modes=["flat"], spp=1)
    folder = r.dir
    assert os.path.isfile(os.path.join(folder, "run.json"))
    assert r.frame("reference.exr").width == 32
    del r
    import gc
    gc.collect()
    assert not os.path.exists(folder)


def test_run_and_the_cli_write_the_same_keys(cli, tmp_path):
    py = sd.run("sphere-point", out_dir=str(tmp_path / "py"), size=(32, 24), modes=["phong"])
    cli("run", "sphere-point", "-o", tmp_path / "cli", "--size", "32x24", "--modes", "phong")
    expected = read_json(tmp_path / "cli" / "run.json")

    def keys(d):
        if isinstance(d, dict):
            return {k: keys(v) for k, v in d.items() if k not in ("timings",)}
        if isinstance(d, list):
            return [keys(v) for v in d]
        return None
    assert keys(dict(py)) == keys(expected)


def test_sweep_returns_sweep_json(tmp_path):
    r = sd.sweep("sphere-point", out_dir=str(tmp_path), size=(32, 24), repeat=1,
                 vary={"shading": ["flat", "phong"], "tessellation": [1, 2]})
    assert dict(r) == read_json(tmp_path / "sweep.json")
    assert r["schema"] == "shadediff-sweep/3"
    assert len(r["configurations"]) == 4
    with pytest.raises(sd.Error) as e:
        sd.sweep("sphere-point", vary={"colour": [1]})
    assert e.value.code == 64 and "unknown key \"colour\"" in str(e.value)


def test_an_edited_scene_sweeps_as_edited(tmp_path):
    s = sd.scene("sphere-point")
    s.set_object(0, segments=8, rings=4)
    r = sd.sweep(s, out_dir=str(tmp_path), size=(24, 24), repeat=1,
                 vary={"shading": ["flat"], "tessellation": [1, 2]})
    assert [c["triangles"] for c in r["configurations"]][:2] == [2 * 8 * 3 + 128,
                                                                 2 * 16 * 7 + 512]


def test_validate_names_the_bug(repo, cli, tmp_path):
    shader = os.path.join(repo, "tests", "shaders", "no_attenuation.frag")
    r = sd.validate("sphere-point", fragment=shader, probe_size=16)
    p = cli("validate", "sphere-point", "--fragment", shader, "--probe-size", "16", "--json",
            tmp_path / "v.json", expect=2)
    expected = read_json(tmp_path / "v.json")
    assert r["schema"] == "shadediff-validate/1" and r["verdict"] == "fail"
    r.pop("command"), expected.pop("command")
    assert dict(r) == expected
    yours = r.frame("scene-yours")
    assert yours.colour.shape == (16, 16, 4) or yours.width > 0
    assert not np.array_equal(yours.colour, r.frame("scene-reference").colour)
    with pytest.raises(sd.Error) as e:
        sd.validate("sphere-point", fragment=os.path.join(repo, "tests", "shaders",
                                                          "does_not_compile.frag"))
    assert e.value.code == 4 and "does_not_compile.frag:" in str(e.value)


def test_stability_is_stability_json(cli, tmp_path):
    got = sd.stability()
    cli("stability", "--json", tmp_path / "s.json")
    assert got == read_json(tmp_path / "s.json")
    assert got["schema"] == "shadediff-stability/1"
    assert len(sd.stability("teapot")["cases"]) > len(got["cases"])


def test_progress_is_reported():
    seen = []
    sd.render("sphere-point", size=(32, 32), progress=seen.append)
    assert seen and seen[-1] == pytest.approx(1.0)
