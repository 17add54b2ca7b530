"""shadediff from Python: render a scene by ray casting and rasterization,
compare the frames, and run the CLI's jobs (docs/python.md).

    import shadediff as sd
    scene = sd.scene("teapot")
    ref = sd.render(scene, renderer="raytrace", shading="exact", size=(240, 180))
    test = sd.render(scene, renderer="raster", shading="gouraud", size=(240, 180))
    print(sd.compare(ref, test)["rms_error"])

Every function calls the same library the `shadediff` command calls; the
results are the documents its --json options and output folders hold.
Errors raise shadediff.Error with the CLI's message (str(e)) and exit code
(e.code: 4 bad input, 5 render failure, 64 usage). Rendering releases the
GIL; the rasterizer keeps one GL context per thread (as the CLI does), so
render from as many threads as you like, each with its own context.
"""

import copy as _copy
import json as _json
import os as _os
import shutil as _shutil
import tempfile as _tempfile
import warnings as _warnings

from . import _shadediff
from ._shadediff import Error, Frame, load, CAUSES

__all__ = ["Error", "Frame", "Scene", "Comparison", "Result", "CAUSES", "scene", "render",
           "compare", "run", "sweep", "validate", "stability", "load", "builtin_scenes"]


def _error(message, code=64):
    """An Error raised on the Python side, with the fields the library's carry."""
    error = Error(message)
    error.code, error.message, error.file, error.line, error.column = code, message, "", 0, 0
    return error


def builtin_scenes():
    """The names of the built-in scenes (`shadediff scenes`)."""
    return _shadediff.builtin_scenes()


def _warn(native):
    for w in native.warnings:
        _warnings.warn(w, stacklevel=3)


class Scene:
    """A scene: its document (the scene format, docs/scene-format.md) and the
    scene the loader built from it. Edits change the document and reload it
    through the same loader, so an edit is checked as a scene file is (a bad
    one raises Error and leaves the scene as it was)."""

    def __init__(self, native, document, anchor, tessellation=1.0):
        self._native = native
        self._document = document
        self._anchor = anchor
        self._tessellation = tessellation
        self._edited = False

    # What `shadediff check --json` says of the scene.
    def check(self):
        """The scene as `shadediff check SCENE --json` describes it."""
        return self._native.check()

    @property
    def name(self):
        return self._native.name

    @property
    def file(self):
        return self._native.path

    @property
    def edited(self):
        """True once the document was changed (it no longer is the file)."""
        return self._edited

    @property
    def camera(self):
        return self.check()["camera"]

    @property
    def lights(self):
        return self.check()["lights"]

    @property
    def materials(self):
        return self.check()["materials"]

    @property
    def objects(self):
        return self.check()["objects"]

    @property
    def triangles(self):
        return self.check()["triangles"]

    @property
    def fingerprint(self):
        return self.check()["fingerprint"]

    def to_dict(self):
        """The scene's document (a copy), in the scene format."""
        return _copy.deepcopy(self._document)

    def to_json(self, indent=2):
        return _json.dumps(self._document, indent=indent)

    def _reload(self, document):
        text = _json.dumps(document, indent=2)
        native = _shadediff.load_scene_text(text, self._anchor, self._tessellation)
        _warn(native)
        self._native, self._document, self._edited = native, document, True
        return self

    def _resolved(self, document, key):
        # "camera": {"frame": ...} or "lights": "rig" become the numbers they resolve to.
        if key == "lights" and not isinstance(document.get("lights"), list) or \
                key == "camera" and "position" not in document.get("camera", {}):
            document[key] = self._native.resolved_view()[key]

    def set_light(self, index, **fields):
        """Changes light `index` (scene-format keys: position, direction,
        color, intensity, ...), e.g. set_light(0, position=[1, 4, 2])."""
        document = self.to_dict()
        self._resolved(document, "lights")
        lights = document["lights"]
        if not 0 <= index < len(lights):
            raise _error(f"set_light: no light {index} (the scene has {len(lights)})")
        lights[index].update(fields)
        return self._reload(document)

    def set_material(self, name, **fields):
        """Changes material `name` (kd, ks, ns, ...), e.g. set_material("porcelain", ns=10)."""
        document = self.to_dict()
        materials = document.setdefault("materials", {})
        if name not in materials and name != "default":
            raise _error(f"set_material: no material \"{name}\" in the document "
                        f"(materials: {', '.join(materials) or 'none'})")
        materials.setdefault(name, {}).update(fields)
        return self._reload(document)

    def set_object(self, name_or_index, **fields):
        """Changes an object (by name or index): tessellation (teapot), segments
        and rings (sphere, torus), subdivisions (plane), transform, material, ..."""
        document = self.to_dict()
        objects = document.get("objects", [])
        index = name_or_index
        if isinstance(name_or_index, str):
            names = [o.get("name", f"{o.get('type')}#{i}") for i, o in enumerate(objects)]
            if name_or_index not in names:
                raise _error(f"set_object: no object \"{name_or_index}\" (objects: "
                            f"{', '.join(names)})")
            index = names.index(name_or_index)
        if not 0 <= index < len(objects):
            raise _error(f"set_object: no object {index} (the scene has {len(objects)})")
        objects[index].update(fields)
        return self._reload(document)

    def set_camera(self, **fields):
        """Changes the camera (position, target, up, fov_y_deg, near, far)."""
        document = self.to_dict()
        self._resolved(document, "camera")
        document["camera"].update(fields)
        return self._reload(document)

    def __repr__(self):
        return f"<shadediff.Scene {self.name}{' (edited)' if self._edited else ''}>"




def scene(source, tessellation=1.0):
    """A Scene from a built-in scene's name, a scene file, a model file (OBJ,
    PLY, STL, glTF, GLB) or a dict in the scene format (relative paths in a
    dict are resolved from the current folder). `tessellation` multiplies
    every primitive's tessellation, as sweep's knob does."""
    if isinstance(source, Scene):
        return source
    if isinstance(source, dict):
        document = _copy.deepcopy(source)
        native = _shadediff.load_scene_text(_json.dumps(document, indent=2),
                                            _os.path.join(_os.getcwd(), "<dict>"), tessellation)
        _warn(native)
        return Scene(native, document, native.path, tessellation)
    native, text, anchor = _shadediff.load_scene(_os.fspath(source), tessellation)
    _warn(native)
    return Scene(native, _json.loads(text), anchor, tessellation)


def render(scene_, renderer="raytrace", **options):
    """Renders a scene (a Scene, or what scene() takes) into a Frame.

    Options as `shadediff render`'s flags: shading, reflection,
    interpolation (default: the scene's), size=(w, h), spp (ray tracer),
    msaa (rasterizer), threads, backend ("osmesa", "egl"), aovs (False:
    colour only), progress (a callable given the finished fraction)."""
    s = scene(scene_)
    return _shadediff.render(s._native, renderer=renderer, **options)


def _frame(x, what):
    if isinstance(x, Frame):
        return x
    if isinstance(x, (str, _os.PathLike)):
        return load(_os.fspath(x))
    try:
        return Frame(x)
    except Error:
        raise
    except Exception as e:
        raise _error(f"compare: {what} is not a Frame, an array or a path ({e})") from None


class Comparison(dict):
    """What `compare --json` writes, as a dict, with the pictures compare
    draws as numpy arrays (H x W x 3 uint8, sRGB)."""

    def __init__(self, native):
        super().__init__(native.json())
        self._native = native

    def heatmap(self, bar=False):
        """The error heatmap (`compare --heatmap`; bar=True: with its scale bar)."""
        return self._native.heatmap(bar)

    def scale_bar(self):
        return self._native.scale_bar()

    def side_by_side(self):
        return self._native.side_by_side()

    def attribution(self):
        """The attribution map with its legend (`compare --attribution`)."""
        return self._native.attribution()

    def causes(self):
        """H x W uint8: each pixel's cause, an index into shadediff.CAUSES."""
        return self._native.causes()

    def flip_map(self):
        """H x W float32 FLIP per pixel (with flip=True), else None."""
        return self._native.flip_map()


def compare(ref, test, **options):
    """Compares `test` against `ref` (Frames, numpy arrays H x W x 3/4 of
    linear colour, or image paths): a Comparison, the dict of `compare
    --json` (schema shadediff-compare/2) with heatmap() and attribution().

    Options as compare's flags: warn, fail, warn_percent, fail_percent,
    hard_warn, hard_fail, channels ("RGB", "A", ...), mask (path or H x W
    array), twin, silhouette_depth, flip, ppd, flip_tonemapper,
    flip_start_exposure, flip_stop_exposure, flip_exposures,
    fail_flip_mean, fail_flip_percentile ("P:T"), colormap, signed,
    heatmap_max, threads."""
    return Comparison(_shadediff.compare(_frame(ref, "ref"), _frame(test, "test"), **options))


class Result(dict):
    """A job's JSON document (run.json, sweep.json, validate.json) as a dict,
    with the folder it wrote (`dir`) and its images as Frames (frame(name))."""

    def __init__(self, document, directory, keep=None, frames=None):
        super().__init__(document)
        self.dir = directory
        self._keep = keep  # a TemporaryDirectory when the job chose the folder
        self._frames = frames or {}

    def frame(self, name):
        """An image the job wrote, by its file name in `dir` ("phong.exr"), as a Frame."""
        if name in self._frames:
            return self._frames[name]
        if self.dir is None:
            raise _error(f"no image \"{name}\" (this job wrote no folder)", 4)
        return load(_os.path.join(self.dir, name))

    def files(self):
        """Every file the job wrote, relative to `dir`."""
        if self.dir is None:
            return []
        out = []
        for root, _, names in _os.walk(self.dir):
            out += [_os.path.relpath(_os.path.join(root, n), self.dir) for n in names]
        return sorted(out)


def _folder(out_dir):
    if out_dir is not None:
        return _os.fspath(out_dir), None
    keep = _tempfile.TemporaryDirectory(prefix="shadediff-")
    return keep.name, keep


def _command(name, scene_, options):
    args = [repr(scene_.name if isinstance(scene_, Scene) else scene_)]
    args += [f"{k}={v!r}" for k, v in options.items() if k != "progress"]
    return f"python: shadediff.{name}({', '.join(args)})"


def run(scene_="teapot", out_dir=None, **options):
    """`shadediff run`: the exact reference, each raster mode and its twin,
    compared; returns run.json as a Result (frame("raster-phong.exr") loads an image).
    Without out_dir the files go to a temporary folder kept as long as the
    Result. Options as run's flags: size, threshold, modes, msaa, spp,
    fail_twin, fail_reference, silhouette_depth, flip, threads, backend,
    progress."""
    s = scene(scene_)
    directory, keep = _folder(out_dir)
    _shadediff.run(s._native, directory, _command("run", scene_, options), **options)
    with open(_os.path.join(directory, "run.json")) as f:
        return Result(_json.load(f), directory, keep)


def sweep(scene_, out_dir=None, **options):
    """`shadediff sweep`: sweep.json as a Result. vary={"shading": ["flat",
    "phong"], "tessellation": [1, 2, 4]} (keys renderer, shading,
    reflection, tessellation, msaa, spp, size); size, repeat,
    reference_spp, reference_tessellation, threshold, silhouette_depth,
    target_error, target_metric, flip, threads, backend, progress.
    Tessellations other than 1 reload the scene from its file: an edited
    Scene is saved into the folder first (scene.json) and swept from there."""
    s = scene(scene_)
    directory, keep = _folder(out_dir)
    if s.edited or s.file.endswith("<dict>"):
        path = _os.path.join(directory, "scene.json")
        with open(path, "w") as f:
            f.write(s.to_json())
        s = scene(path, s._tessellation)
    _shadediff.sweep(s._native, directory, _command("sweep", scene_, options), **options)
    with open(_os.path.join(directory, "sweep.json")) as f:
        return Result(_json.load(f), directory, keep)


def validate(scene_, fragment=None, out_dir=None, **options):
    """`shadediff validate`: the shader (fragment=PATH or fragment_source=TEXT,
    optional vertex/vertex_source) against shadediff's model on the scene and
    the probe scenes; validate.json as a Result, each probe's images as
    Frames: frame("PROBE-reference"), frame("PROBE-yours"),
    frame("PROBE-explained"). Options: reflection, probe_size, backend,
    progress; with out_dir every file `validate -o DIR` writes."""
    s = scene(scene_)
    if fragment is not None:
        options["fragment"] = _os.fspath(fragment)
    if out_dir is not None:
        options["out_dir"] = _os.fspath(out_dir)
    text, probes = _shadediff.validate(s._native, _command("validate", scene_, options), **options)
    frames = {}
    for name, images in probes.items():
        for kind, frame in images.items():
            if frame is not None:
                frames[f"{name}-{kind}"] = frame
    return Result(_json.loads(text), options.get("out_dir"), None, frames)


def stability(scene_=None, backend="osmesa"):
    """`shadediff stability --json`: the model at its extremes in float,
    double and GLSL (with the scene's materials and lights when given)."""
    native = None if scene_ is None else scene(scene_)._native
    return _json.loads(_shadediff.stability(native, backend))
