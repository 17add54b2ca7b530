#include "report/page.h"

#include "src/util/embedded.h"
#include "src/util/error.h"

namespace shadediff {
namespace report_templates {  // report/CMakeLists.txt
extern const EmbeddedFile kFiles[];
extern const std::size_t kFileCount;
}  // namespace report_templates

namespace report {

std::string renderPage(std::string_view templateName, const kainjow::mustache::data& view,
                       std::string_view owner) {
    kainjow::mustache::mustache page(embeddedText(
        {report_templates::kFiles, report_templates::kFileCount}, templateName, owner));
    if (!page.is_valid())
        throw Error(ExitCode::RenderFailure, std::string(owner) + ": " + page.error_message());
    return page.render(view);
}

}  // namespace report
}  // namespace shadediff
