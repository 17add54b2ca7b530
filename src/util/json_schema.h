// JSON files checked against a JSON schema (draft 7, valijson), with errors
// that read like a compiler's: FILE:LINE:COL at the offending value, quoting
// it. Used for scene files (src/load/scene.schema.json) and suite manifests
// (pipeline/manifest.schema.json).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/util/json_locations.h"

namespace shadediff {

// Parses `text`, the contents of `path`. Throws Error(BadInput) at the place
// nlohmann stopped ("FILE:L:C: invalid JSON: ..."), or at a number literal
// beyond double's range; `what` names the file's kind in that message ("a
// scene", "a manifest"). Checks the nesting first (checkJsonDepth).
nlohmann::json parseJsonText(const std::string& path, const std::string& text,
                             const std::string& what);

// Throws Error(BadInput) at the bracket where `text` (the contents of `path`)
// nests deeper than InputLimits::maxJsonDepth (src/util/limits.h): "FILE:L:C:
// nested too deep: ...". Every parser of a user's JSON calls it first, so
// that no recursive walk (the location scanner, the schema validator) meets
// a document deeper than the limit.
void checkJsonDepth(const std::string& path, std::string_view text);

// A value as an error message quotes it: its JSON, cut at 40 characters.
std::string describeJson(const nlohmann::json& v);

class JsonSchema {
public:
    // `forms`: keys (JSON pointers) that take one of several forms (a
    // "oneOf"), with what to say is expected there. `chooseEnum`: where
    // several "enum"s constrain properties of one name, picks the list of
    // choices (JSON texts, ", "-separated) for an instance pointer; default:
    // the first.
    using EnumChooser =
        std::function<std::string(const std::string& pointer, const std::vector<std::string>&)>;
    explicit JsonSchema(const std::string& schemaText,
                        std::vector<std::pair<std::string, std::string>> forms = {},
                        EnumChooser chooseEnum = {});
    ~JsonSchema();
    JsonSchema(const JsonSchema&) = delete;
    JsonSchema& operator=(const JsonSchema&) = delete;

    // Throws Error(BadInput) at the most specific violation: an unknown key
    // at the key, anything else at the value, for people ("must be >= 1, got
    // 0", "\"fast\" is not one of \"flat\", \"gouraud\"").
    void validate(const nlohmann::json& doc, const JsonLocations& where) const;

    struct Impl;  // the parsed schema and its enums (json_schema.cpp)

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace shadediff
