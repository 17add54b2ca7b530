#include "cli/compare_aovs.h"

#include "src/error.h"

namespace shadediff::cli {

void lendAovs(const std::string& path, Frame& ref, Frame& test,
              std::vector<std::string>& objectNames) {
    FrameInfo info;
    const Frame aovs = readFrame(path, &info);
    if (!aovs.hasIds())
        throw Error(ExitCode::BadInput,
                    "compare: --aovs " + path +
                        " has no object and primitive ids (an EXR written by shadediff render "
                        "or run carries them)");
    for (const Frame* f : {&ref, &test})
        if (f->width != aovs.width || f->height != aovs.height)
            throw Error(ExitCode::SizeMismatch,
                        "compare: image sizes differ: --aovs " + std::to_string(aovs.width) + "x" +
                            std::to_string(aovs.height) + ", " +
                            (f == &ref ? "reference " : "test ") + std::to_string(f->width) + "x" +
                            std::to_string(f->height));
    for (Frame* f : {&ref, &test}) {
        f->objectId = aovs.objectId;
        f->primitiveId = aovs.primitiveId;
        f->depth = aovs.depth;
        f->normal = aovs.normal;
    }
    objectNames = info.objectNames;
}

}  // namespace shadediff::cli
