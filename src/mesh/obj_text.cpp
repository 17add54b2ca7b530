// Lexing shared by the OBJ and MTL scans (obj_parts.h).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "src/mesh/obj_parts.h"

namespace shadediff::obj {
namespace {

bool isBlank(char c) { return c == ' ' || c == '\t'; }

// Decimal exponent of the first significant digit of a decimal number token
// ("123" -> 2, "0.001" -> -3, "5e7" -> 7), saturated; only used to tell an
// overflowing token from an underflowing one.
long long decimalMagnitude(std::string_view s) {
    std::size_t i = 0;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    long long mag = 0;
    bool found = false;
    std::size_t intDigits = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
        if (!found && s[i] != '0') found = true;
        if (found) ++intDigits;
        ++i;
    }
    if (found) mag = static_cast<long long>(intDigits) - 1;
    if (i < s.size() && s[i] == '.') {
        ++i;
        long long place = -1;
        while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
            if (!found && s[i] != '0') {
                found = true;
                mag = place;
            }
            --place;
            ++i;
        }
    }
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        bool negative = i < s.size() && s[i] == '-';
        if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
        long long e = 0;
        while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
            e = std::min<long long>(e * 10 + (s[i] - '0'), 1'000'000'000);
            ++i;
        }
        mag += negative ? -e : e;
    }
    return mag;
}

}  // namespace

void tokenize(std::string_view line, std::vector<Token>& out) {
    out.clear();
    std::size_t i = 0;
    for (;;) {
        while (i < line.size() && isBlank(line[i])) ++i;
        if (i >= line.size()) return;
        std::size_t j = i;
        while (j < line.size() && !isBlank(line[j])) ++j;
        out.push_back({line.substr(i, j - i), static_cast<int>(i + 1)});
        i = j;
    }
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && isBlank(s.front())) s.remove_prefix(1);
    while (!s.empty() && isBlank(s.back())) s.remove_suffix(1);
    return s;
}

std::string quoted(std::string_view s) {
    constexpr std::size_t kMax = 40;
    if (s.size() > kMax) return "\"" + std::string(s.substr(0, kMax)) + "...\"";
    return "\"" + std::string(s) + "\"";
}

[[noreturn]] void failAt(const std::string& file, int line, int column,
                         const std::string& message) {
    throwBadInput(SourceLocation{file, line, column}, message);
}

NumberStatus parseReal(std::string_view s, float* out) {
    std::string_view body = s;
    if (body.size() >= 2 && body[0] == '+' && body[1] != '+' && body[1] != '-')
        body.remove_prefix(1);
    if (body.empty()) return NumberStatus::Malformed;
    double value = 0.0;
    auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), value);
    if (end != body.data() + body.size()) return NumberStatus::Malformed;
    if (ec == std::errc::result_out_of_range) {
        if (decimalMagnitude(body) > 0) return NumberStatus::NotFinite;
        value = 0.0;  // underflow
    } else if (ec != std::errc()) {
        return NumberStatus::Malformed;
    }
    // Values at or above this round to infinity as float.
    constexpr double kFloatOverflow = 0x1.ffffffp+127;
    if (!std::isfinite(value) || std::fabs(value) >= kFloatOverflow) return NumberStatus::NotFinite;
    *out = static_cast<float>(value);
    return NumberStatus::Ok;
}

bool parseInteger(std::string_view s, long long* out, bool* overflow) {
    *overflow = false;
    std::string_view body = s;
    if (body.size() >= 2 && body[0] == '+' && body[1] != '-') body.remove_prefix(1);
    if (body.empty()) return false;
    auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), *out);
    if (end != body.data() + body.size()) return false;
    if (ec == std::errc::result_out_of_range) {
        *overflow = true;
        return true;
    }
    return ec == std::errc();
}

}  // namespace shadediff::obj
