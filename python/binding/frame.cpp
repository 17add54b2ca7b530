// shadediff.Frame: a frame's planes as numpy arrays over its own memory
// (no copy: each array's base is the Frame), save() and load() as the CLI
// writes and reads images, and frames made from numpy arrays.
#include <cstring>

#include "python/binding/binding.h"
#include "src/image/imageio.h"
#include "src/scene/frame_info.h"
#include "src/util/error.h"

namespace shadediff::python {
namespace {

// A view of `count` values per pixel of type T at `data`, kept alive by
// `owner` (the Python Frame); None when the plane is empty.
template <typename T>
py::object plane(const py::object& owner, const PyFrame& f, const void* data, std::size_t size,
                 int count) {
    if (size == 0) return py::none();
    std::vector<py::ssize_t> shape = {f.frame.height, f.frame.width};
    std::vector<py::ssize_t> strides = {py::ssize_t(sizeof(T)) * f.frame.width * count,
                                        py::ssize_t(sizeof(T)) * count};
    if (count > 1) {
        shape.push_back(count);
        strides.push_back(sizeof(T));
    }
    return py::array_t<T>(shape, strides, static_cast<const T*>(data), owner);
}

// An H x W (x C) array of `channels` values per pixel (C absent when 1), as float32/uint32.
template <typename T>
py::array_t<T, py::array::c_style | py::array::forcecast> input(const py::object& array,
                                                                const std::string& name, int width,
                                                                int height, int channels) {
    auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(array);
    if (!a) usage("Frame: " + name + " is not an array of numbers");
    const bool ok = channels == 1 ? a.ndim() == 2 : a.ndim() == 3 && a.shape(2) == channels;
    if (!ok || a.shape(0) != height || a.shape(1) != width)
        usage("Frame: " + name + " must be " + std::to_string(height) + " x " +
              std::to_string(width) + (channels > 1 ? " x " + std::to_string(channels) : "") +
              " (the colour's height and width)");
    return a;
}

template <typename T, typename Plane>
void copyPlane(const py::object& array, const std::string& name, Plane& plane, int width,
               int height, int channels) {
    if (array.is_none()) return;
    const auto a = input<T>(array, name, width, height, channels);
    plane.resize(std::size_t(width) * height);
    std::memcpy(plane.data(), a.data(), plane.size() * sizeof(plane[0]));
}

// A Frame from numpy: colour H x W x 3 or 4, linear float (any float or
// integer dtype converted), or uint8 taken as 8-bit sRGB as a PNG is.
std::shared_ptr<PyFrame> fromArrays(const py::object& colour, const py::object& depth,
                                    const py::object& normal, const py::object& objectId,
                                    const py::object& primitiveId) {
    auto a = py::array::ensure(colour);
    if (!a || a.ndim() != 3 || (a.shape(2) != 3 && a.shape(2) != 4) || a.shape(0) < 1 ||
        a.shape(1) < 1)
        usage(
            "Frame: colour must be an H x W x 3 or H x W x 4 array (linear RGB(A); uint8: "
            "sRGB-encoded)");
    const int height = int(a.shape(0)), width = int(a.shape(1)), channels = int(a.shape(2));
    auto f = std::make_shared<PyFrame>();
    f->frame = Frame(width, height);
    f->hasAlpha = channels == 4;
    f->floatColour = !a.dtype().is(py::dtype::of<std::uint8_t>());
    f->label = "frame";
    const auto c = input<float>(colour, "colour", width, height, channels);
    const float* src = c.data();
    for (std::size_t i = 0; i < f->frame.pixelCount(); ++i, src += channels) {
        glm::vec4& p = f->frame.rgba[i];
        for (int k = 0; k < channels; ++k) p[k] = src[k];
        if (channels == 3) p.a = f->floatColour ? 1.0f : 255.0f;
        if (!f->floatColour)
            p = {srgbDecode(p.r / 255), srgbDecode(p.g / 255), srgbDecode(p.b / 255), p.a / 255};
    }
    copyPlane<float>(depth, "depth", f->frame.depth, width, height, 1);
    copyPlane<float>(normal, "normal", f->frame.normal, width, height, 3);
    copyPlane<std::uint32_t>(objectId, "object_id", f->frame.objectId, width, height, 1);
    copyPlane<std::uint32_t>(primitiveId, "primitive_id", f->frame.primitiveId, width, height, 1);
    if (f->frame.objectId.empty() != f->frame.primitiveId.empty())
        usage("Frame: object_id and primitive_id come together (compare's regions need both)");
    return f;
}

std::shared_ptr<PyFrame> load(const std::string& path) {
    auto f = std::make_shared<PyFrame>();
    {
        py::gil_scoped_release release;
        f->frame = readFrame(path, &f->info);
        // What compare makes of the file (compare/read.h): its header's alpha
        // and whether its colour is float.
        const imageio::ImageHeader header = imageio::backend().header(path);
        f->hasAlpha = header.hasAlpha;
        f->floatColour = header.floatColour;
    }
    f->label = path;
    return f;
}

}  // namespace

const FrameInfo& PyFrame::describe() {
    if (source) {
        info = describeFrame(source->scene, settings, renderer, frame);
        source.reset();
    }
    return info;
}

void bindFrame(py::module_& m) {
    py::class_<PyFrame, std::shared_ptr<PyFrame>>(
        m, "Frame",
        "A rendered or loaded image: linear float RGBA with its AOVs, as numpy arrays over the "
        "frame's own memory (docs/python.md)")
        .def(py::init(&fromArrays), py::arg("colour"), py::kw_only(), py::arg("depth") = py::none(),
             py::arg("normal") = py::none(), py::arg("object_id") = py::none(),
             py::arg("primitive_id") = py::none())
        .def_property_readonly("width", [](const PyFrame& f) { return f.frame.width; })
        .def_property_readonly("height", [](const PyFrame& f) { return f.frame.height; })
        .def_property_readonly(
            "colour",
            [](const py::object& self) {
                const PyFrame& f = self.cast<const PyFrame&>();
                return plane<float>(self, f, f.frame.rgba.data(), f.frame.rgba.size(), 4);
            },
            "H x W x 4 float32, linear RGBA, row 0 at the top")
        .def_property_readonly(
            "depth",
            [](const py::object& self) {
                const PyFrame& f = self.cast<const PyFrame&>();
                return plane<float>(self, f, f.frame.depth.data(), f.frame.depth.size(), 1);
            },
            "H x W float32, eye-space depth (positive; inf where nothing was hit), or None")
        .def_property_readonly(
            "normal",
            [](const py::object& self) {
                const PyFrame& f = self.cast<const PyFrame&>();
                return plane<float>(self, f, f.frame.normal.data(), f.frame.normal.size(), 3);
            },
            "H x W x 3 float32, world-space shading normal (0 where nothing was hit), or None")
        .def_property_readonly(
            "object_id",
            [](const py::object& self) {
                const PyFrame& f = self.cast<const PyFrame&>();
                return plane<std::uint32_t>(self, f, f.frame.objectId.data(),
                                            f.frame.objectId.size(), 1);
            },
            "H x W uint32, index into the scene's objects (0xFFFFFFFF: nothing hit), or None")
        .def_property_readonly(
            "primitive_id",
            [](const py::object& self) {
                const PyFrame& f = self.cast<const PyFrame&>();
                return plane<std::uint32_t>(self, f, f.frame.primitiveId.data(),
                                            f.frame.primitiveId.size(), 1);
            },
            "H x W uint32, triangle within its object (0xFFFFFFFF: nothing hit), or None")
        .def_property_readonly(
            "material_id",
            [](const py::object& self) {
                PyFrame& f = self.cast<PyFrame&>();
                const FrameInfo& info = f.describe();
                return plane<std::uint32_t>(self, f, info.materialId.data(), info.materialId.size(),
                                            1);
            },
            "H x W uint32, index into material_names (0xFFFFFFFF: nothing hit), or None")
        .def_property_readonly("object_names", [](PyFrame& f) { return f.describe().objectNames; })
        .def_property_readonly("material_names",
                               [](PyFrame& f) { return f.describe().materialNames; })
        .def_property_readonly(
            "info",
            [](PyFrame& f) {
                const FrameInfo& info = f.describe();
                py::dict d;
                d["renderer"] = info.renderer;
                d["shading"] = info.shading;
                d["reflection"] = info.reflection;
                d["scene"] = info.sceneName;
                d["fingerprint"] = info.sceneFingerprint;
                return d;
            },
            "What the EXR records: renderer, shading, reflection, scene, fingerprint")
        .def_property_readonly("timings", [](const PyFrame& f) { return fromJson(f.timings); })
        .def(
            "save",
            [](PyFrame& f, const std::string& path) {
                const FrameInfo& info = f.describe();
                py::gil_scoped_release release;
                writeFrame(f.frame, path, info);
            },
            py::arg("path"),
            "Writes by extension as `shadediff render -o` does: .exr (float, every AOV, the "
            "view's metadata), .png (8-bit sRGB), ...; '-' is not a file here")
        .def("__repr__", [](PyFrame& f) {
            const FrameInfo& info = f.describe();
            return "<shadediff.Frame " + std::to_string(f.frame.width) + "x" +
                   std::to_string(f.frame.height) +
                   (info.renderer.empty() ? "" : " " + info.renderer + " " + info.shading) + ">";
        });
    m.def("load", &load, py::arg("path"),
          "Reads an image as compare does (any format OIIO reads; shadediff's EXR AOVs and "
          "metadata come back)");
}

}  // namespace shadediff::python
