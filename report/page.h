// The one way a report's HTML is made: one of the templates compiled in
// (report/*.html.mustache, report/CMakeLists.txt) rendered with a view.
// mustache HTML-escapes every {{value}}; every number comes from the view.
#pragma once

#include <string>
#include <string_view>

#include <kainjow/mustache.hpp>

namespace shadediff::report {

// TEMPLATE is the file's name ("report.html.mustache"); OWNER starts the
// message of a template that does not parse ("run: report template").
std::string renderPage(std::string_view templateName, const kainjow::mustache::data& view,
                       std::string_view owner);

}  // namespace shadediff::report
