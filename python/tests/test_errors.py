# Bad arguments are the CLI's bad flags: shadediff.Error, code 64 (usage),
# the option named; bad input is code 4; different sizes code 3.
import numpy as np
import pytest

import shadediff as sd


@pytest.mark.parametrize("options,words", [
    ({"renderer": "opengl"}, "renderer: \"opengl\" is not one of raytrace, raster"),
    ({"shading": "smooth"}, "shading: \"smooth\" is not one of flat, gouraud, phong, exact"),
    ({"size": (0, 10)}, "size"),
    ({"size": (1e9, 1e9)}, "size"),
    ({"size": "64x48"}, "size"),
    ({"spp": 0}, "spp: must be [1..4096], got 0"),
    ({"msaa": 3}, "msaa: expected 1, 2, 4, 8 or 16"),
    ({"threads": "two"}, "threads: expected a whole number"),
    ({"sizes": (4, 4)}, "unknown option \"sizes\""),
])
def test_render_usage_errors(options, words):
    with pytest.raises(sd.Error) as e:
        sd.render("sphere-point", **options)
    assert e.value.code == 64, e.value
    assert words in str(e.value)


def test_compare_errors(tmp_path):
    a = np.zeros((4, 4, 3), np.float32)
    with pytest.raises(sd.Error) as e:
        sd.compare(a, np.zeros((4, 5, 3), np.float32))
    assert e.value.code == 3 and "sizes differ" in str(e.value)
    with pytest.raises(sd.Error) as e:
        sd.compare(a, a, warn=-1)
    assert e.value.code == 64 and "warn" in str(e.value)
    with pytest.raises(sd.Error) as e:
        sd.compare(a, a, colormap="jet")
    assert e.value.code == 64
    with pytest.raises(sd.Error) as e:
        sd.compare(a, str(tmp_path / "missing.exr"))
    assert e.value.code == 4 and "missing.exr" in str(e.value)
    with pytest.raises(sd.Error) as e:
        sd.compare(a, "not an image")
    assert e.value.code == 4
    with pytest.raises(sd.Error) as e:
        sd.compare(a, object())
    assert e.value.code == 64


def test_a_save_to_a_bad_path_is_bad_input(tmp_path):
    f = sd.Frame(np.zeros((2, 2, 4), np.float32))
    with pytest.raises(sd.Error) as e:
        f.save(str(tmp_path / "no-folder" / "x.exr"))
    assert e.value.code == 4
    with pytest.raises(sd.Error) as e:
        f.save(str(tmp_path / "x.unknown"))
    assert e.value.code == 64 and "unknown image format" in str(e.value)
    assert not list(tmp_path.iterdir())  # nothing half-written
