#include "src/util/embedded.h"

#include "src/util/error.h"

namespace shadediff {

const EmbeddedFile* findEmbedded(std::span<const EmbeddedFile> files, std::string_view path) {
    for (const EmbeddedFile& f : files)
        if (path == f.path) return &f;
    return nullptr;
}

std::string embeddedText(std::span<const EmbeddedFile> files, std::string_view path,
                         std::string_view owner) {
    const EmbeddedFile* f = findEmbedded(files, path);
    if (!f)
        throw Error(ExitCode::RenderFailure,
                    std::string(owner) + ": " + std::string(path) + " is not embedded");
    return std::string(f->data, f->size);
}

}  // namespace shadediff
