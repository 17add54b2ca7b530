# compare(): the document `compare --json` writes, for the same frames, and
# its pictures.
import numpy as np
import pytest

import shadediff as sd
from conftest import read_json

SIZE = (64, 48)


@pytest.fixture(scope="module")
def pair():
    s = sd.scene("teapot")
    ref = sd.render(s, renderer="raytrace", shading="exact", size=SIZE)
    test = sd.render(s, renderer="raster", shading="gouraud", size=SIZE)
    return ref, test


def without_labels(doc):
    doc = dict(doc)
    for key in ("reference", "test"):
        doc.pop(key, None)
    return doc


@pytest.mark.parametrize("options,flags", [
    ({}, []),
    ({"fail": 0.05, "warn": 0.01, "fail_percent": 2}, ["--fail", "0.05", "--warn", "0.01",
                                                       "--fail-percent", "2"]),
    ({"flip": True}, ["--flip"]),
    ({"channels": "RGB", "silhouette_depth": 0.05}, ["--channels", "RGB",
                                                     "--silhouette-depth", "0.05"]),
])
def test_compare_equals_the_cli_json(pair, cli, tmp_path, options, flags):
    ref, test = pair
    ref.save(str(tmp_path / "ref.exr"))
    test.save(str(tmp_path / "test.exr"))
    got = sd.compare(ref, test, **options)
    cli("compare", tmp_path / "ref.exr", tmp_path / "test.exr", "--json", tmp_path / "c.json",
        *flags, expect=got["exit_code"])
    expected = read_json(tmp_path / "c.json")
    assert list(got.keys()) == list(expected.keys())
    assert without_labels(got) == without_labels(expected)
    assert got["schema"] == "shadediff-compare/2"
    # Paths compare as the CLI's files do, labels included.
    from_paths = sd.compare(str(tmp_path / "ref.exr"), str(tmp_path / "test.exr"), **options)
    assert dict(from_paths) == expected


def test_pictures_are_numpy_images(pair):
    ref, test = pair
    c = sd.compare(ref, test)
    h, w = SIZE[1], SIZE[0]
    heat = c.heatmap()
    assert heat.shape == (h, w, 3) and heat.dtype == np.uint8
    assert c.heatmap(bar=True).shape[0] > h
    att = c.attribution()
    assert att.dtype == np.uint8 and att.shape[1] == max(w, att.shape[1]) and att.shape[0] > h
    causes = c.causes()
    assert causes.shape == (h, w)
    counts = np.bincount(causes.ravel(), minlength=len(sd.CAUSES))
    assert {sd.CAUSES[k]: int(n) for k, n in enumerate(counts)} == c["attribution"]
    assert c.flip_map() is None
    assert sd.compare(ref, test, flip=True).flip_map().shape == (h, w)
    assert c.side_by_side().shape[1] >= 3 * w


def test_numpy_arrays_compare_as_rgb_images():
    rng = np.random.default_rng(1)
    a = rng.random((8, 8, 3), dtype=np.float32)
    b = a.copy()
    b[2, 3, 1] += 0.25
    c = sd.compare(a, b)
    assert c["channels"] == ["R", "G", "B"]
    assert c["error"]["max"]["value"] == pytest.approx(0.25, abs=1e-6)
    assert c["error"]["max"]["x"] == 3 and c["error"]["max"]["y"] == 2
    assert c["verdict"] == "fail" and c["exit_code"] == 2
    assert sd.compare(a, a)["verdict"] == "pass"
    mask = np.ones((8, 8))
    mask[2, 3] = 0
    assert sd.compare(a, b, mask=mask)["verdict"] == "pass"
