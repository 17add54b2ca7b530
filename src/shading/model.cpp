#include "src/shading/model.h"

#include "src/embedded.h"

namespace shadediff {
namespace shaders {
extern const EmbeddedFile kFiles[];
extern const std::size_t kFileCount;
}  // namespace shaders

const std::string& shading::modelSource() {
    static const std::string text(shaders::kFiles[0].data, shaders::kFiles[0].size);
    return text;
}

}  // namespace shadediff
