// printf-style text for the reports people read in a terminal (compare's
// figures, check's scene).
#pragma once

#include <string>

namespace shadediff::report {

// Appends the printf formatting of FORMAT to `out`, however long.
[[gnu::format(printf, 2, 3)]] void appendf(std::string& out, const char* format, ...);

}  // namespace shadediff::report
