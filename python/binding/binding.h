// The Python module's C++ side (python/shadediff/ is its Python side):
// plain conversions between the library's data and Python's, nothing that
// renders, compares or writes by itself. docs/python.md is the user's page.
#pragma once

#include <memory>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <nlohmann/json.hpp>

#include "src/image/frame.h"
#include "src/scene/scene.h"

namespace shadediff::python {

namespace py = pybind11;

// A frame as Python holds it: the pixels (Frame), what its EXR records
// (FrameInfo: renderer, mode, camera, names, material ids) and what compare
// needs to know of where the colour came from.
struct PyScene;
struct PyFrame {
    Frame frame;
    FrameInfo info;                  // for rendered frames filled on first use (describe())
    bool hasAlpha = true;            // the colour has an alpha channel (rendered frames, EXR: yes)
    bool floatColour = true;         // linear float colour (rendered, EXR); false: decoded 8-bit
    std::string label;               // compare's label: the path it was read from, or "frame"
    nlohmann::ordered_json timings;  // render(): where the time went (seconds); null otherwise
    // render(): what describeFrame needs to fill `info` when it is first asked for.
    std::shared_ptr<const PyScene> source;
    RenderSettings settings;
    std::string renderer;

    // `info`, filled from the scene it was rendered from (src/scene/frame_info.h).
    const FrameInfo& describe();
};

// A loaded scene (the scene document lives on the Python side, which
// reloads it after an edit).
struct PyScene {
    Scene scene;
    std::string path;  // the document's anchor: relative paths are resolved from its folder
};

// Throws Error(Usage) "WHAT": a bad argument, as the CLI's bad flag (exit 64).
[[noreturn]] void usage(const std::string& message);

// A Python object as JSON and back (through the json module's text, so that
// Python's floats keep every bit).
nlohmann::ordered_json toJson(const py::handle& object);
py::object fromJson(const nlohmann::ordered_json& json);

// An enum by toString's name, or Error(Usage) "OPTION: \"V\" is not one of A, B".
template <typename E, std::size_t N>
E enumArgument(const std::string& option, const std::string& value, const E (&values)[N]) {
    if (auto e = parseEnum(value, values)) return *e;
    usage(option + ": \"" + value + "\" is not one of " + enumNames(values));
}

// (width, height) from Python, checked as the CLI's --size is: W, H >= 1,
// within SHADEDIFF_MAX_IMAGE_PIXELS and the memory limit; Error(Usage).
void sizeArgument(const py::handle& size, int& width, int& height);

void bindFrame(py::module_& m);
void bindScene(py::module_& m);
void bindCompare(py::module_& m);
void bindJobs(py::module_& m);

}  // namespace shadediff::python
