// The schema of compare's JSON (compare/compare_result.schema.json), checked
// with valijson: one place for every test that validates a document.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

namespace shadediff::testing_support {

// The schema's complaints about `doc`, one a line; empty when it is valid.
inline std::string compareSchemaErrors(const nlohmann::json& doc) {
    std::ifstream in(std::string(SHADEDIFF_SOURCE_DIR) + "/compare/compare_result.schema.json");
    if (!in) return "the schema file compare/compare_result.schema.json is missing";
    const nlohmann::json schemaDoc = nlohmann::json::parse(in);
    valijson::Schema schema;
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter schemaAdapter(schemaDoc);
    parser.populateSchema(schemaAdapter, schema);
    valijson::Validator validator;
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter docAdapter(doc);
    std::ostringstream errors;
    if (!validator.validate(schema, docAdapter, &results)) {
        valijson::ValidationResults::Error e;
        while (results.popError(e)) {
            for (const std::string& c : e.context) errors << c;
            errors << ": " << e.description << "\n";
        }
    }
    return errors.str();
}

}  // namespace shadediff::testing_support
