#include "src/util/json_schema.h"

#include <cctype>
#include <cstdlib>
#include <regex>

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "src/util/error.h"
#include "src/util/limits.h"

namespace shadediff {

using json = nlohmann::json;

struct JsonSchema::Impl {
    valijson::Schema schema;
    std::vector<std::pair<std::string, std::string>> forms;
    std::vector<std::pair<std::string, std::string>> enums;  // (property name, choices)
    EnumChooser chooseEnum;

    // The choices of the "enum" constraining the property at `pointer`.
    // An element of a list ("/cases/0/shading/2") takes its list's.
    std::string enumChoices(const std::string& pointer) const {
        std::string key = pointer.substr(pointer.rfind('/') + 1);
        if (!key.empty() && key.find_first_not_of("0123456789") == std::string::npos &&
            pointer.rfind('/') != std::string::npos && pointer.rfind('/') > 0) {
            const std::string parent = pointer.substr(0, pointer.rfind('/'));
            key = parent.substr(parent.rfind('/') + 1);
        }
        std::vector<std::string> matches;
        for (const auto& [k, list] : enums)
            if (k == key) matches.push_back(list);
        if (matches.empty()) return "";
        return matches.size() > 1 && chooseEnum ? chooseEnum(pointer, matches) : matches.front();
    }
};

std::string describeJson(const json& v) {
    std::string s = v.dump();
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

namespace {

// The literal in nlohmann's "number overflow parsing '1e400'".
std::string numberLiteralOf(const json::out_of_range& e) {
    const std::string s = e.what();
    const std::size_t close = s.rfind('\'');
    const std::size_t open =
        close == std::string::npos || close == 0 ? std::string::npos : s.rfind('\'', close - 1);
    if (open == std::string::npos) return "?";
    return s.substr(open + 1, close - open - 1);
}

// Where `literal` first stands as a whole number token (not inside a longer
// one), or text.size() when it does not.
std::size_t findNumberLiteral(const std::string& text, const std::string& literal) {
    const auto numberChar = [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+';
    };
    for (std::size_t at = text.find(literal); !literal.empty() && at != std::string::npos;
         at = text.find(literal, at + 1)) {
        const std::size_t end = at + literal.size();
        if ((at == 0 || !numberChar(text[at - 1])) &&
            (end == text.size() || !numberChar(text[end])))
            return at;
    }
    return text.size();
}

// nlohmann's parse_error text without its "[json.exception...] parse error
// at line L, column C: " prefix (we print our own location).
std::string parseErrorText(const json::parse_error& e) {
    std::string s = e.what();
    static const std::regex prefix(
        R"(^\[json\.exception\.[a-z_]+\.[0-9]+\] parse error( at line [0-9]+, column [0-9]+)?: )");
    return "invalid JSON: " + std::regex_replace(s, prefix, "");
}

// valijson's context ["<root>", "[objects]", "[0]"] as a JSON pointer,
// resolved against the document so "[0]" is an index in arrays, a key in objects.
std::string contextPointer(const std::vector<std::string>& context, const json& doc) {
    std::string pointer;
    const json* node = &doc;
    for (std::size_t i = 1; i < context.size(); ++i) {
        const std::string& c = context[i];
        std::string token =
            c.size() >= 2 && c.front() == '[' && c.back() == ']' ? c.substr(1, c.size() - 2) : c;
        pointer = jsonPointerAppend(pointer, token);
        if (node && node->is_object() && node->contains(token)) {
            node = &(*node)[token];
        } else if (node && node->is_array()) {
            std::size_t index = std::strtoul(token.c_str(), nullptr, 10);
            node = index < node->size() ? &(*node)[index] : nullptr;
        } else {
            node = nullptr;
        }
    }
    return pointer;
}

// Schema keywords that wrap another failure; the wrapped one is the useful one.
bool isWrapperMessage(const std::string& d) { return d.rfind("Failed to validate", 0) == 0; }

// Every "enum" in the schema, by the property name it constrains (or the
// name of the definition holding it: a property "$ref"s a definition of its
// own name).
std::vector<std::pair<std::string, std::string>> enumTable(const json& schema) {
    std::vector<std::pair<std::string, std::string>> out;
    std::function<void(const json&)> walk = [&](const json& node) {
        if (!node.is_object()) return;
        for (const char* holder : {"properties", "definitions"})
            if (node.contains(holder) && node[holder].is_object())
                for (const auto& [key, sub] : node[holder].items())
                    if (sub.is_object() && sub.contains("enum")) {
                        std::string list;
                        for (const json& v : sub["enum"])
                            list += (list.empty() ? "" : ", ") + v.dump();
                        out.emplace_back(key, list);
                    }
        for (const auto& [key, sub] : node.items()) walk(sub);
    };
    walk(schema);
    return out;
}

// "3.000000" -> "3".
std::string trimNumber(std::string s) {
    if (s.find('.') == std::string::npos) return s;
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
}

const char* jsonTypeName(const json& v) {
    switch (v.type()) {
        case json::value_t::object:
            return "an object";
        case json::value_t::array:
            return "an array";
        case json::value_t::string:
            return "a string";
        case json::value_t::boolean:
            return "a boolean";
        case json::value_t::null:
            return "null";
        case json::value_t::number_integer:
        case json::value_t::number_unsigned:
            return "an integer";
        default:
            return "a number";
    }
}

// valijson's description rewritten for people, quoting the user's value.
std::string describeSchemaError(const JsonSchema::Impl& schema, const std::string& d,
                                const std::string& pointer, const json* value) {
    std::smatch m;
    std::string got = value ? describeJson(*value) : "";
    // Keys that take one of two forms (a "oneOf" in the schema): valijson
    // reports the first form's failure, which reads as if only it existed.
    for (const auto& [at, expected] : schema.forms)
        if (pointer == at) return std::string("expected ") + expected + ", got " + got;
    static const std::regex bound(
        "Expected number (greater|less) than( or equal to)? (-?[0-9.e+]+)");
    if (std::regex_search(d, m, bound)) {
        std::string op = std::string(m[1] == "greater" ? ">" : "<") + (m[2].matched ? "=" : "");
        return "must be " + op + " " + trimNumber(m[3]) + ", got " + got;
    }
    static const std::regex items("Array should contain no (fewer|more) than ([0-9]+) elements");
    if (std::regex_search(d, m, items))
        return std::string("expected ") + (m[1] == "fewer" ? "at least " : "at most ") +
               std::string(m[2]) + " elements, got " + std::to_string(value ? value->size() : 0);
    static const std::regex required("Missing required property '(.*)'");
    if (std::regex_search(d, m, required))
        return "missing required key \"" + std::string(m[1]) + "\"";
    if (d.find("enum values") != std::string::npos) {
        std::string choices = schema.enumChoices(pointer);
        return got + " is not one of " + (choices.empty() ? "the allowed values" : choices);
    }
    if (d.find("'type' constraint") != std::string::npos)
        return std::string("has the wrong type: ") + (value ? jsonTypeName(*value) : "") + " " +
               got;
    if (d.find("string length") != std::string::npos || d.find("minLength") != std::string::npos)
        return "must not be empty";
    return d + (got.empty() ? "" : " (value: " + got + ")");
}

// The one error we report: the most specific one valijson found.
[[noreturn]] void throwSchemaError(const JsonSchema::Impl& schema,
                                   const valijson::ValidationResults& results, const json& doc,
                                   const JsonLocations& where) {
    const valijson::ValidationResults::Error* best = nullptr;
    for (const auto& e : results) {
        if (isWrapperMessage(e.description)) continue;
        if (!best || e.context.size() > best->context.size()) best = &e;
    }
    if (!best) best = &*results.begin();
    std::string pointer = contextPointer(best->context, doc);
    std::string display = pointer.empty() ? "the top level" : pointer;
    const std::string& d = best->description;
    static const std::regex unknownKey(
        "could not be validated using 'properties' or "
        "'additionalProperties' constraints: '(.*)'\\.");
    std::smatch m;
    if (std::regex_search(d, m, unknownKey)) {
        std::string key = m[1];
        std::string member = jsonPointerAppend(pointer, key);
        throwBadInput(where.key(member), "unknown key \"" + key + "\" in " + display);
    }
    const json* value = nullptr;
    if (json::json_pointer ptr(pointer); doc.contains(ptr)) value = &doc[ptr];
    throwBadInput(where.value(pointer),
                  display + ": " + describeSchemaError(schema, d, pointer, value));
}

}  // namespace

json parseJsonText(const std::string& path, const std::string& text, const std::string& what) {
    checkJsonDepth(path, text);
    try {
        return json::parse(text);
    } catch (const json::parse_error& e) {
        // e.byte is the 1-based index of the last character read.
        throwBadInput(locationOfOffset(path, text, e.byte == 0 ? 0 : e.byte - 1),
                      parseErrorText(e));
    } catch (const json::out_of_range& e) {
        // 406: a number literal beyond double's range, such as 1e400. nlohmann
        // gives no position, only the literal: the first place it stands alone.
        const std::string literal = numberLiteralOf(e);
        throwBadInput(locationOfOffset(path, text, findNumberLiteral(text, literal)),
                      "invalid JSON: the number " + literal + " is out of range (" + what +
                          "'s numbers are doubles, at most about 1.8e308 in magnitude)");
    }
}

void checkJsonDepth(const std::string& path, std::string_view text) {
    const std::uint64_t limit = inputLimits().maxJsonDepth;
    if (const std::size_t at = jsonTooDeepAt(text, limit); at != std::string_view::npos)
        throwBadInput(locationOfOffset(path, std::string(text.substr(0, at)), at),
                      jsonTooDeepMessage(limit));
}

JsonSchema::JsonSchema(const std::string& schemaText,
                       std::vector<std::pair<std::string, std::string>> forms,
                       EnumChooser chooseEnum)
    : impl_(std::make_unique<Impl>()) {
    const json doc = json::parse(schemaText);
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter adapter(doc);
    parser.populateSchema(adapter, impl_->schema);
    impl_->forms = std::move(forms);
    impl_->enums = enumTable(doc);
    impl_->chooseEnum = std::move(chooseEnum);
}

JsonSchema::~JsonSchema() = default;

void JsonSchema::validate(const json& doc, const JsonLocations& where) const {
    valijson::Validator validator;
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter target(doc);
    if (!validator.validate(impl_->schema, target, &results))
        throwSchemaError(*impl_, results, doc, where);
}

}  // namespace shadediff
