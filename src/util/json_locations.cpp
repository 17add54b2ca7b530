#include "src/util/json_locations.h"

#include <unordered_set>

namespace shadediff {

std::string jsonPointerAppend(const std::string& pointer, const std::string& token) {
    std::string out = pointer + "/";
    for (char c : token) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

namespace {

// Recursive descent over valid JSON, recording the position of every value.
class Scanner {
public:
    Scanner(const std::string& file, const std::string& text,
            std::unordered_map<std::string, JsonPosition>& out)
        : file_(file), text_(text), out_(out) {}

    void run() {
        skipSpace();
        value("", 0, 0);
    }

private:
    void advance() {
        if (text_[pos_] == '\n') {
            ++line_;
            column_ = 1;
        } else {
            ++column_;
        }
        ++pos_;
    }
    bool more() const { return pos_ < text_.size(); }
    char peek() const { return more() ? text_[pos_] : '\0'; }
    void skipSpace() {
        while (more() && (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r'))
            advance();
    }

    std::string string() {
        std::string s;
        advance();  // opening quote
        while (more() && peek() != '"') {
            if (peek() == '\\') {
                advance();
                char e = peek();
                switch (e) {
                    case 'n':
                        s += '\n';
                        break;
                    case 't':
                        s += '\t';
                        break;
                    case 'r':
                        s += '\r';
                        break;
                    case 'b':
                        s += '\b';
                        break;
                    case 'f':
                        s += '\f';
                        break;
                    case 'u':  // keep \uXXXX as written: only positions matter here
                        s += "\\u";
                        break;
                    default:
                        s += e;
                        break;
                }
                advance();
                continue;
            }
            s += peek();
            advance();
        }
        if (more()) advance();  // closing quote
        return s;
    }

    void value(const std::string& pointer, int keyLine, int keyColumn) {
        JsonPosition p{line_, column_, keyLine ? keyLine : line_, keyLine ? keyColumn : column_};
        out_[pointer] = p;
        char c = peek();
        if (c == '{') {
            advance();
            std::unordered_set<std::string> seen;
            skipSpace();
            while (more() && peek() != '}') {
                int kl = line_, kc = column_;
                std::string key = string();
                if (!seen.insert(key).second)
                    throwBadInput({file_, kl, kc}, "duplicate key \"" + key + "\"");
                skipSpace();
                advance();  // ':'
                skipSpace();
                value(jsonPointerAppend(pointer, key), kl, kc);
                skipSpace();
                if (peek() == ',') advance();
                skipSpace();
            }
            if (more()) advance();
        } else if (c == '[') {
            advance();
            skipSpace();
            int index = 0;
            while (more() && peek() != ']') {
                value(jsonPointerAppend(pointer, std::to_string(index++)), 0, 0);
                skipSpace();
                if (peek() == ',') advance();
                skipSpace();
            }
            if (more()) advance();
        } else if (c == '"') {
            string();
        } else {
            while (more() && peek() != ',' && peek() != '}' && peek() != ']' && peek() != ' ' &&
                   peek() != '\n' && peek() != '\r' && peek() != '\t')
                advance();
        }
    }

    const std::string& file_;
    const std::string& text_;
    std::unordered_map<std::string, JsonPosition>& out_;
    std::size_t pos_ = 0;
    int line_ = 1, column_ = 1;
};

}  // namespace

JsonLocations::JsonLocations(const std::string& file, const std::string& text)
    : file_(file), text_(text) {
    Scanner(file_, text_, positions_).run();
}

const JsonPosition* JsonLocations::find(const std::string& pointer) const {
    std::string p = pointer;
    while (true) {
        auto it = positions_.find(p);
        if (it != positions_.end()) return &it->second;
        if (p.empty()) return nullptr;
        p = p.substr(0, p.rfind('/'));
    }
}

SourceLocation JsonLocations::value(const std::string& pointer) const {
    const JsonPosition* p = find(pointer);
    return p ? SourceLocation{file_, p->line, p->column} : SourceLocation{file_, 0, 0};
}

SourceLocation JsonLocations::key(const std::string& pointer) const {
    const JsonPosition* p = find(pointer);
    return p ? SourceLocation{file_, p->keyLine, p->keyColumn} : SourceLocation{file_, 0, 0};
}

SourceLocation JsonLocations::at(std::size_t offset) const {
    return locationOfOffset(file_, text_, offset);
}

SourceLocation locationOfOffset(const std::string& file, const std::string& text,
                                std::size_t offset) {
    int line = 1, column = 1;
    for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return {file, line, column};
}

}  // namespace shadediff
