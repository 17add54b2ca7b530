# scene(), render(), Frame: shapes, dtypes, no copies, save() as the CLI.
import numpy as np
import pytest

import shadediff as sd

SIZE = (64, 48)


@pytest.fixture(scope="module")
def teapot():
    return sd.scene("teapot")


@pytest.mark.parametrize("renderer,shading", [("raytrace", "exact"), ("raster", "gouraud")])
def test_planes_have_their_shapes_and_dtypes(teapot, renderer, shading):
    f = sd.render(teapot, renderer=renderer, shading=shading, size=SIZE)
    w, h = SIZE
    assert (f.width, f.height) == SIZE
    assert f.colour.shape == (h, w, 4) and f.colour.dtype == np.float32
    assert f.depth.shape == (h, w) and f.depth.dtype == np.float32
    assert f.normal.shape == (h, w, 3) and f.normal.dtype == np.float32
    for plane in (f.object_id, f.primitive_id, f.material_id):
        assert plane.shape == (h, w) and plane.dtype == np.uint32
    # The teapot and the table are hit, the sky is not: ids, depth and
    # normals say so the same way.
    hit = f.object_id != 0xFFFFFFFF
    assert 0 < hit.sum() < w * h
    assert np.all(np.isinf(f.depth[~hit])) and np.all(f.depth[hit] > 0)
    assert set(np.unique(f.object_id[hit])) == {0, 1}
    assert f.object_names == ["teapot", "table"]
    assert np.allclose(np.linalg.norm(f.normal[hit], axis=-1), 1, atol=1e-3)
    assert f.info["renderer"] == renderer and f.info["shading"] == shading
    assert f.colour[hit][:, :3].max() > 0.1
    assert f.timings["samples"] == 1


def test_planes_are_views_of_the_frame_not_copies(teapot):
    f = sd.render(teapot, renderer="raster", size=SIZE)
    a = f.colour
    assert not a.flags.owndata and a.base is not None
    a[0, 0, 0] = 123.0
    assert f.colour[0, 0, 0] == 123.0  # the same memory, seen again
    del f
    assert a[0, 0, 0] == 123.0  # the array keeps its frame alive


def test_aovs_off_gives_colour_only(teapot):
    f = sd.render(teapot, renderer="raster", size=SIZE, aovs=False)
    assert f.colour.shape == (SIZE[1], SIZE[0], 4)
    assert f.depth is None and f.object_id is None


def test_the_scene_settings_apply_unless_given():
    s = sd.scene("gouraud-highlight")
    assert s.check()["render"]["shading"] == "gouraud"
    f = sd.render(s, renderer="raster", size=(32, 32))
    assert f.info["shading"] == "gouraud"
    g = sd.render(s, renderer="raster", size=(32, 32), shading="phong")
    assert g.info["shading"] == "phong"
    assert not np.array_equal(f.colour, g.colour)


def test_save_writes_what_the_cli_writes(teapot, cli, tmp_path):
    f = sd.render(teapot, renderer="raster", shading="phong", size=SIZE)
    f.save(str(tmp_path / "py.exr"))
    f.save(str(tmp_path / "py.png"))
    cli("render", "teapot", "--renderer", "raster", "--shading", "phong", "--size", "64x48",
        "-o", tmp_path / "cli.exr")
    cli("render", "teapot", "--renderer", "raster", "--shading", "phong", "--size", "64x48",
        "-o", tmp_path / "cli.png")
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    a, b = sd.load(str(tmp_path / "py.exr")), sd.load(str(tmp_path / "cli.exr"))
    for plane in ("colour", "depth", "normal", "object_id", "primitive_id", "material_id"):
        assert np.array_equal(getattr(a, plane), getattr(b, plane)), plane
    assert a.info == b.info


def test_frames_from_numpy():
    rgb = np.full((4, 5, 3), 0.5, dtype=np.float64)
    f = sd.Frame(rgb)
    assert f.colour.shape == (4, 5, 4) and np.all(f.colour[..., 3] == 1)
    assert f.depth is None
    with pytest.raises(sd.Error) as e:
        sd.Frame(np.zeros((4, 5)))
    assert e.value.code == 64
    with pytest.raises(sd.Error) as e:
        sd.Frame(rgb, depth=np.zeros((5, 4)))
    assert e.value.code == 64 and "depth" in str(e.value)


def test_render_from_two_threads_each_with_its_context(teapot):
    import threading
    one = sd.render(teapot, renderer="raster", size=SIZE).colour.copy()
    out = {}

    def work(k):
        out[k] = sd.render(teapot, renderer="raster", size=SIZE).colour.copy()
    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(np.array_equal(out[k], one) for k in range(2))


def test_the_gil_is_released_while_rendering(teapot):
    # A thread that counts while another renders. Its rate is measured first
    # while the main thread sleeps (the GIL free); during a render that
    # releases the GIL it keeps much of it, during one that held the GIL it
    # would count only in the switch intervals (5 ms) around the call:
    # measured on this project's 2-core VM under load: 0.50-0.53 of the rate
    # with the release, 0.10-0.12 with the release taken out of render().
    import threading
    import time
    counting = threading.Event()
    stop = threading.Event()
    count = [0]

    def counter():
        counting.set()
        while not stop.is_set():
            count[0] += 1
    t = threading.Thread(target=counter)
    t.start()
    counting.wait()
    c0, t0 = count[0], time.perf_counter()
    time.sleep(0.2)
    rate = (count[0] - c0) / (time.perf_counter() - t0)
    c0, t0 = count[0], time.perf_counter()
    sd.render(teapot, renderer="raytrace", size=(256, 192), spp=16, threads=1)
    during = (count[0] - c0) / (time.perf_counter() - t0)
    stop.set()
    t.join()
    assert during > 0.3 * rate, f"counted at {during / rate:.2f} of its rate"


def test_rss_stays_bounded_over_1000_renders():
    s = sd.scene("sphere-point")

    def rss_mib():
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * 4096 / 2**20
    for _ in range(50):
        sd.render(s, renderer="raster", size=(16, 16)).colour
    start = rss_mib()
    for _ in range(1000):
        f = sd.render(s, renderer="raster", size=(16, 16))
        f.colour, f.depth, f.material_id
    grown = rss_mib() - start
    # A leaked frame of 16 x 16 with its AOVs is ~13 KiB: 1000 of them, 13 MiB.
    assert grown < 8, f"RSS grew {grown:.1f} MiB over 1000 renders"


def test_a_warm_render_reuses_its_freed_planes():
    # The module keeps freed frames' memory (src/util/memory.h): a warm
    # render allocates its planes (480 x 360: colour, depth, normal, ids,
    # about 6.6 MiB, 1,700 pages) from memory the last one freed, rather
    # than page-faulting fresh memory in. A count of page faults, not a time.
    import resource
    s = sd.scene("teapot")
    for _ in range(3):
        sd.render(s, renderer="raster", shading="phong", size=(480, 360))
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(10):
        sd.render(s, renderer="raster", shading="phong", size=(480, 360))
    faults = (resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before) / 10
    assert faults < 200, f"{faults:.0f} page faults per warm render"
