#include "pipeline/command_options.h"

#include <cmath>
#include <cstdio>

namespace shadediff::pipeline {

std::string rangeText(const OptionSpec& s) {
    const double big = OptionSpec::kBig;
    char text[96];
    if (s.lo == -big && s.hi == big) return "NUMBER";
    if (s.hi == big)
        std::snprintf(text, sizeof text, "%s%g", s.openLow ? ">" : ">=", s.lo);
    else if (s.lo == -big)
        std::snprintf(text, sizeof text, "<=%g", s.hi);
    else
        std::snprintf(text, sizeof text, "%s%g..%g]", s.openLow ? "(" : "[", s.lo, s.hi);
    return text;
}

std::string rangeProblem(const OptionSpec& s, double x, const std::string& text) {
    const double big = OptionSpec::kBig;
    if (std::isinf(x)) {
        if (!s.allowInfinity) return "must be finite, got " + text;
        if (x > 0 ? s.hi < big : s.lo > -big) return "must be " + rangeText(s) + ", got " + text;
        return {};
    }
    if (x < s.lo || (s.openLow && x == s.lo) || x > s.hi)
        return "must be " + rangeText(s) + ", got " + text;
    return {};
}

}  // namespace shadediff::pipeline
