// Line and column of every value in a JSON text, keyed by JSON pointer
// (RFC 6901, e.g. "/objects/2/radius"). nlohmann-json keeps no positions, so
// scene errors would otherwise have no line: this is a small scanner over text
// that has already parsed, run once per scene file.
#pragma once

#include <string>
#include <unordered_map>

#include "src/util/error.h"

namespace shadediff {

struct JsonPosition {
    int line = 0, column = 0;        // of the value (1-based)
    int keyLine = 0, keyColumn = 0;  // of its key, for object members (else = value)
};

class JsonLocations {
public:
    // Scans `text`. Throws Error(BadInput) at the second occurrence of a key
    // that appears twice in one object (nlohmann would silently keep one).
    JsonLocations(const std::string& file, const std::string& text);

    // The value at `pointer`, or its nearest ancestor that exists.
    SourceLocation value(const std::string& pointer) const;
    // The key of the member at `pointer` (the value for array elements).
    SourceLocation key(const std::string& pointer) const;

    // Line and column of byte offset `offset` (0-based) in the text.
    SourceLocation at(std::size_t offset) const;

private:
    const JsonPosition* find(const std::string& pointer) const;
    std::string file_;
    std::string text_;
    std::unordered_map<std::string, JsonPosition> positions_;
};

// Line and column (1-based) of byte offset `offset` (0-based) in `text`;
// past the end, the end's.
SourceLocation locationOfOffset(const std::string& file, const std::string& text,
                                std::size_t offset);

// Appends a reference token to a JSON pointer, escaping '~' and '/'.
std::string jsonPointerAppend(const std::string& pointer, const std::string& token);

}  // namespace shadediff
