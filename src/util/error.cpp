#include "src/util/error.h"

#include <sstream>

namespace shadediff {

std::string formatDiagnostic(const SourceLocation& where, const std::string& message) {
    // (A stream, not string concatenation: GCC 12 warns falsely on the latter, PR105329.)
    std::ostringstream out;
    if (!where.file.empty()) {
        out << where.file;
        if (where.line > 0) {
            out << ':' << where.line;
            if (where.column > 0) out << ':' << where.column;
        }
        out << ": ";
    }
    out << message;
    return out.str();
}

}  // namespace shadediff
