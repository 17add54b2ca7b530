// libFuzzer target: an OBJ file and the MTL file it may name, through
// loadObj (tinyobjloader + shadediff's checks, normals, materials).
//
// Input: the OBJ text, optionally followed by kMtlSeparator and the MTL
// text. They are written to fuzz.obj and fuzz.mtl in a private temporary
// folder (loadObj reads files), so `mtllib fuzz.mtl` in the OBJ part loads the
// MTL part. Anything thrown other than shadediff::Error is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/fuzz_files.h"
#include "src/mesh/obj_loader.h"
#include "src/util/error.h"

namespace {

// A comment line in OBJ syntax, so a seed stays a readable OBJ file.
constexpr std::string_view kMtlSeparator = "\n#--- fuzz.mtl ---\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    const std::size_t split = input.find(kMtlSeparator);
    const std::string_view obj = input.substr(0, split);
    const std::string_view mtl = split == std::string_view::npos
                                     ? std::string_view()
                                     : input.substr(split + kMtlSeparator.size());
    const std::string& dir = shadediff::fuzz::scratchDirectory();
    shadediff::fuzz::writeScratchFile(dir + "/fuzz.obj", obj);
    shadediff::fuzz::writeScratchFile(dir + "/fuzz.mtl", mtl);
    try {
        const shadediff::ObjMesh mesh = shadediff::loadObj(dir + "/fuzz.obj");
        (void)mesh;
    } catch (const shadediff::Error&) {
        // A bad mesh, answered with a message: the expected outcome.
    }
    return 0;
}
