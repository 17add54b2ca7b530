// libFuzzer target: a PLY, STL, glTF or GLB file through loadModel (the scans
// of model_scan*.cpp, then assimp, then the mesh builder: welding, normals,
// node transforms, materials).
//
// The input is the whole file; its first byte picks the extension it is
// written with, as the formats begin: 'p' (ply) .ply, '{' .gltf, 'g' ("glTF")
// .glb, anything else .stl (ASCII "solid" or a binary header). OBJ has its
// own target (fuzz_obj). Models of more than kMaxElements triangles or
// vertices are refused before assimp runs, as the memory guard refuses them
// in the product. Anything thrown other than shadediff::Error is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/fuzz_files.h"
#include "src/mesh/model_loader.h"
#include "src/util/error.h"

namespace {

constexpr std::size_t kMaxElements = std::size_t(1) << 20;

const char* extensionFor(std::string_view input) {
    if (input.empty()) return ".stl";
    switch (input[0]) {
        case 'p':
            return ".ply";
        case '{':
            return ".gltf";
        case 'g':
            return ".glb";
        default:
            return ".stl";
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    const std::string path = shadediff::fuzz::scratchDirectory() + "/fuzz" + extensionFor(input);
    shadediff::fuzz::writeScratchFile(path, input);
    try {
        const shadediff::Model model = shadediff::loadModel(path, [](std::size_t elements) {
            if (elements > kMaxElements)
                throw shadediff::Error(shadediff::ExitCode::BadInput, "too large for the fuzzer");
        });
        (void)model;
    } catch (const shadediff::Error&) {
        // A bad model, answered with a message: the expected outcome.
    }
    return 0;
}
