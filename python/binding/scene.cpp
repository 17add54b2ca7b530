// Scenes for Python: loaded by the scene loader the CLI uses, from a name, a
// file or the text of a document the Python side edits; inspected as
// `shadediff check --json` describes them (report/scene_json.h).
#include <cmath>
#include <filesystem>

#include "pipeline/scene_argument.h"
#include "python/binding/binding.h"
#include "report/scene_json.h"
#include "src/load/scene_loader.h"
#include "src/mesh/model_loader.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::python {
namespace {

LoadOptions loadOptions(double tessellation) {
    if (!(tessellation > 0) || !std::isfinite(tessellation))
        usage("scene: tessellation must be a finite number > 0, got " +
              std::to_string(tessellation));
    LoadOptions options;
    options.tessellation = tessellation;
    return withEnvironmentLimits(options);
}

// What a SCENE argument of the CLI names (a scene file, a model file, a
// built-in scene), loaded, with the text of its document and the path that
// anchors the document's relative paths.
py::tuple loadArgument(const std::string& arg, double tessellation) {
    const LoadOptions options = loadOptions(tessellation);
    const std::optional<std::string> path = pipeline::sceneArgumentPath(arg);
    auto scene = std::make_shared<PyScene>();
    std::string text;
    {
        py::gil_scoped_release release;
        scene->scene = loadScene(*path, options);
        scene->path = *path;
        text = modelFormatOf(*path)
                   ? modelSceneText(*path, std::filesystem::path(*path).filename().string())
                   : readTextFile(*path);
    }
    // A model's document names the model by its file name, from a scene
    // file that would sit beside it.
    const std::string anchor = modelFormatOf(*path) ? *path + ".scene.json" : *path;
    return py::make_tuple(scene, text, anchor);
}

std::shared_ptr<PyScene> loadText(const std::string& text, const std::string& anchor,
                                  double tessellation) {
    const LoadOptions options = loadOptions(tessellation);
    auto scene = std::make_shared<PyScene>();
    py::gil_scoped_release release;
    scene->scene = loadSceneFromText(anchor, text, options);
    scene->path = anchor;
    return scene;
}

// The scene's camera and lights as scene-file values (numbers, also where
// the file says "frame" or "rig"), as `shadediff scene from` writes them.
py::object resolvedView(const PyScene& s) {
    const nlohmann::ordered_json doc =
        nlohmann::ordered_json::parse(modelSceneText("view.obj", "view.obj", &s.scene));
    return fromJson({{"camera", doc["camera"]}, {"lights", doc["lights"]}});
}

}  // namespace

void bindScene(py::module_& m) {
    py::class_<PyScene, std::shared_ptr<PyScene>>(m, "NativeScene",
                                                  "A loaded scene (shadediff.Scene holds one)")
        .def("check", [](const PyScene& s) { return fromJson(report::checkJson(s.scene)); })
        .def("resolved_view", &resolvedView)
        .def_property_readonly("name", [](const PyScene& s) { return s.scene.name; })
        .def_property_readonly("path", [](const PyScene& s) { return s.path; })
        .def_property_readonly("warnings", [](const PyScene& s) { return s.scene.warnings; });
    m.def("load_scene", &loadArgument, py::arg("arg"), py::arg("tessellation") = 1.0);
    m.def("load_scene_text", &loadText, py::arg("text"), py::arg("anchor"),
          py::arg("tessellation") = 1.0);
    m.def("builtin_scenes", [] {
        std::vector<std::string> names;
        for (const BuiltinScene& s : builtinScenes()) names.push_back(s.name);
        return names;
    });
}

}  // namespace shadediff::python
