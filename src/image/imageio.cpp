#include "src/image/imageio.h"

#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "src/util/error.h"
#include "src/util/files.h"

#if !defined(SHADEDIFF_IMAGEIO_RELATIVE) || !defined(SHADEDIFF_IMAGEIO_INSTALLED)
#error "SHADEDIFF_IMAGEIO_RELATIVE and SHADEDIFF_IMAGEIO_INSTALLED are set by src/CMakeLists.txt"
#endif

namespace shadediff::imageio {
namespace {

namespace fs = std::filesystem;

// The module's entry point (src/image/imageio/backend.cpp): its table, or nullptr
// when it was built for another Backend layout.
using EntryPoint = const Backend* (*)(int version);
constexpr const char* kEntryPoint = "shadediff_imageio_backend";

// Where to look, in order.
std::vector<fs::path> candidates() {
    std::vector<fs::path> paths;
    if (const char* env = std::getenv("SHADEDIFF_IMAGEIO"); env && *env) {
        paths.emplace_back(env);
        return paths;  // asked for: nothing else is tried
    }
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    // Linked into a shared object (the Python extension, python/): beside
    // that object first, where its package keeps its own copy. The main
    // program's link map has an empty name.
    Dl_info info{};
    link_map* object = nullptr;
    if (dladdr1(reinterpret_cast<void*>(&candidates), &info, reinterpret_cast<void**>(&object),
                RTLD_DL_LINKMAP) &&
        object && object->l_name && object->l_name[0] == '/')
        paths.push_back(fs::path(object->l_name).parent_path() / "libshadediff_imageio.so");
    if (!ec) paths.push_back((self.parent_path() / SHADEDIFF_IMAGEIO_RELATIVE).lexically_normal());
    paths.emplace_back(SHADEDIFF_IMAGEIO_INSTALLED);
    return paths;
}

const Backend* load(std::string& why) {
    for (const fs::path& path : candidates()) {
        std::error_code ec;
        if (!fs::is_regular_file(path, ec)) {
            why += (why.empty() ? "" : "; ") + path.string() + ": not found";
            continue;
        }
        // RTLD_LOCAL: the module's copies of core's functions stay its own.
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* e = dlerror();
            why += (why.empty() ? "" : "; ") + std::string(e ? e : path.string() + ": cannot load");
            continue;
        }
        auto entry = reinterpret_cast<EntryPoint>(dlsym(handle, kEntryPoint));
        const Backend* table = entry ? entry(kBackendVersion) : nullptr;
        if (table) return table;  // kept loaded until exit
        why +=
            (why.empty() ? "" : "; ") + path.string() + ": built for another version of shadediff";
        dlclose(handle);
    }
    return nullptr;
}

}  // namespace

const Backend& backend() {
    static std::once_flag once;
    static const Backend* table = nullptr;
    static std::string why;
    std::call_once(once, [] { table = load(why); });
    if (!table)
        throw Error(ExitCode::RenderFailure,
                    "cannot load the image I/O module (OpenImageIO): " + why +
                        " (SHADEDIFF_IMAGEIO may name libshadediff_imageio.so's path)");
    return *table;
}

void writeEncoded(const std::string& path, const EncodeRequest& request) {
    std::vector<unsigned char> encoded;
    const std::string reason = backend().encode(request, encoded);
    if (!reason.empty()) throw Error(ExitCode::BadInput, "cannot write " + path + ": " + reason);
    writeOutput(path,
                std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()),
                OutputKind::Binary);
}

}  // namespace shadediff::imageio
