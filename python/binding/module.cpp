// PYBIND11_MODULE: the extension `shadediff._shadediff`, its error type and
// the conversions every part shares (binding.h).
#include <cstdint>

#include "python/binding/binding.h"
#include "src/load/scene_loader.h"
#include "src/util/error.h"
#include "src/util/memory.h"

namespace shadediff::python {

void usage(const std::string& message) { throw Error(ExitCode::Usage, message); }

nlohmann::ordered_json toJson(const py::handle& object) {
    const py::module_ json = py::module_::import("json");
    std::string text;
    try {
        text = py::str(json.attr("dumps")(object, py::arg("allow_nan") = false));
    } catch (const py::error_already_set& e) {
        usage(std::string("not representable as JSON: ") + e.what());
    }
    return nlohmann::ordered_json::parse(text);
}

py::object fromJson(const nlohmann::ordered_json& json) {
    return py::module_::import("json").attr("loads")(json.dump());
}

void sizeArgument(const py::handle& size, int& width, int& height) {
    std::int64_t w = 0, h = 0;
    if (!py::isinstance<py::sequence>(size) || py::isinstance<py::str>(size) || py::len(size) != 2)
        usage("size: expected (width, height), got " + std::string(py::repr(size)));
    try {
        const py::sequence t = py::reinterpret_borrow<py::sequence>(size);
        w = t[0].cast<std::int64_t>();
        h = t[1].cast<std::int64_t>();
    } catch (const py::cast_error&) {
        usage("size: expected (width, height) as whole numbers, got " +
              std::string(py::repr(size)));
    }
    const LoadOptions limits = withEnvironmentLimits();
    const std::string text = std::to_string(w) + "x" + std::to_string(h);
    if (w < 1 || h < 1 || w > 9999999 || h > 9999999)
        usage("size: expected (width, height) with both >= 1, got (" + std::to_string(w) + ", " +
              std::to_string(h) + ")");
    if (std::uint64_t(w) * std::uint64_t(h) > limits.maxImagePixels)
        usage("size " + text + ": " + std::to_string(std::uint64_t(w) * std::uint64_t(h)) +
              " pixels is more than the limit of " + std::to_string(limits.maxImagePixels) +
              " pixels; set SHADEDIFF_MAX_IMAGE_PIXELS to raise it");
    if (const std::string problem = imageMemoryProblem(int(w), int(h), limits); !problem.empty())
        usage("size " + text + ": " + problem);
    width = int(w);
    height = int(h);
}

}  // namespace shadediff::python

PYBIND11_MODULE(_shadediff, m) {
    namespace py = pybind11;
    using namespace shadediff::python;
    m.doc() = "shadediff's library: render, compare, run, sweep, validate (docs/python.md)";
    // A warm render frees its frame's planes and allocates them again:
    // kept in the process (up to 256 MiB of them), they are reused instead
    // of page-faulted in afresh (docs/python.md, "Memory").
    shadediff::keepFreedMemory(std::size_t(256) << 20);
    // shadediff.Error: the CLI's message (str(e)) and exit code (e.code: 4
    // bad input, 5 render failure, 64 usage, ...), and where (e.file,
    // e.line, e.column; "" and 0 when unknown).
    static py::exception<shadediff::Error> error(m, "Error");
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const shadediff::Error& e) {
            py::object instance = py::handle(error.ptr())(e.what());
            instance.attr("code") = int(e.code());
            instance.attr("message") = e.message();
            instance.attr("file") = e.where().file;
            instance.attr("line") = e.where().line;
            instance.attr("column") = e.where().column;
            PyErr_SetObject(error.ptr(), instance.ptr());
        }
    });
    bindFrame(m);
    bindScene(m);
    bindCompare(m);
    bindJobs(m);
}
