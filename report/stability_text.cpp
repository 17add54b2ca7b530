#include "report/stability_text.h"

#include <algorithm>
#include <cstdio>

#include "report/appendf.h"

namespace shadediff::report {

std::string stabilityText(const pipeline::StabilityResult& r) {
    std::string out;
    int width = 4;
    for (const pipeline::StabilityRow& row : r.rows)
        width = std::max(width, int(row.modelCase.name.size()));
    appendf(out, "%-*s %12s %12s %8s  %s\n", width, "case", "float/double", "GLSL/double",
            "NaN/Inf", "documented behaviour");
    for (const pipeline::StabilityRow& row : r.rows) {
        char fcol[32], gcol[32];
        std::snprintf(fcol, sizeof fcol, "%.3g", row.floatError);
        std::snprintf(gcol, sizeof gcol, row.haveGlsl ? "%.3g%s" : "n/a", row.glslError,
                      row.finding ? " *" : "");
        appendf(out, "%-*s %12s %12s %8s  %s\n", width, row.modelCase.name.c_str(), fcol, gcol,
                row.nonFinite ? "YES" : "no", row.modelCase.behaviour.c_str());
    }
    appendf(out, "\nerrors: max over RGB of |x - double| / max(|double|, 1e-6)\n");
    appendf(out,
            "float is enough while its error stays under %g (a quarter of an 8-bit step at "
            "full intensity): %s\n",
            pipeline::kFloatEnough,
            r.floatLimit.empty() ? "in every specular-exponent case above"
                                 : ("it is not from " + r.floatLimit +
                                    " on: distrust a rasterizer's highlights at such exponents")
                                       .c_str());
    if (r.findings)
        appendf(out,
                "* %d case(s) where the GLSL implementation differs from double by more than "
                "float rounding (see the column)\n",
                r.findings);
    if (!r.glslError.empty()) appendf(out, "GLSL column missing: %s\n", r.glslError.c_str());
    return out;
}

}  // namespace shadediff::report
