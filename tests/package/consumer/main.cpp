// Compares two 4x2 frames through the installed library: one pixel differs
// by 0.5 in R. Prints "pixels 8 over_fail 1 max 0.5 verdict fail".
#include <cstdio>

#include "compare/compare.h"
#include "compare/json.h"

int main() {
    shadediff::Frame ref(4, 2), test(4, 2);
    test.at(1, 1).r = 0.5f;
    shadediff::compare::CompareOptions options;
    options.channels = 3;
    const shadediff::compare::CompareResult r =
        shadediff::compare::compareFrames(ref, test, options);
    const auto json = shadediff::compare::toJson(r);
    std::printf("pixels %llu over_fail %llu max %g verdict %s\n",
                static_cast<unsigned long long>(r.pixels),
                static_cast<unsigned long long>(r.overFail.count), r.max.value,
                json["verdict"].get<std::string>().c_str());
    return 0;
}
