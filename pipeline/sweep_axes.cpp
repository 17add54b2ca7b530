#include "pipeline/sweep_axes.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "pipeline/scene_argument.h"
#include "src/util/error.h"

namespace shadediff::pipeline {
namespace {

const char* const kKeys[] = {"renderer", "shading", "reflection", "tessellation",
                             "msaa",     "spp",     "size"};

[[noreturn]] void usage(const std::string& what) { throw Error(ExitCode::Usage, "sweep: " + what); }

std::vector<std::string> splitList(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ',')) out.push_back(item);
    if (!s.empty() && s.back() == ',') out.push_back("");
    return out;
}

double positiveNumber(const std::string& key, const std::string& v) {
    std::size_t used = 0;
    double d = 0;
    try {
        d = std::stod(v, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != v.size() || !(d > 0) || !std::isfinite(d))
        usage("--vary " + key + ": \"" + v + "\" is not a positive number");
    return d;
}

int positiveInt(const std::string& key, const std::string& v, int max) {
    const double d = positiveNumber(key, v);
    if (d != std::floor(d) || d > max)
        usage("--vary " + key + ": \"" + v + "\" is not a whole number in 1.." +
              std::to_string(max));
    return int(d);
}

template <typename E, std::size_t N>
E enumValue(const std::string& key, const std::string& v, const E (&values)[N]) {
    if (auto e = parseEnum(v, values)) return *e;
    usage("--vary " + key + ": \"" + v + "\" is not one of " + enumNames(values));
}

// One --vary KEY=V1,V2,... into its axis, every value checked.
void addAxis(SweepAxes& axes, const std::string& arg, std::set<std::string>& seen) {
    const std::size_t eq = arg.find('=');
    if (eq == std::string::npos) usage("--vary \"" + arg + "\": expected KEY=V1,V2,...");
    const std::string key = arg.substr(0, eq);
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys))
        usage("--vary \"" + arg + "\": unknown key \"" + key +
              "\" (keys: renderer, shading, reflection, tessellation, msaa, spp, size)");
    if (!seen.insert(key).second) usage("--vary " + key + " given twice");
    const std::vector<std::string> values = splitList(arg.substr(eq + 1));
    if (values.empty()) usage("--vary " + key + ": no values");
    for (const std::string& v : values) {
        if (v.empty()) usage("--vary " + key + ": an empty value in \"" + arg + "\"");
        if (key == "renderer") axes.renderer.push_back(enumValue(key, v, kRenderers));
        if (key == "shading") axes.shading.push_back(enumValue(key, v, kShadings));
        if (key == "reflection") axes.reflection.push_back(enumValue(key, v, kReflections));
        if (key == "tessellation") axes.tessellation.push_back(positiveNumber(key, v));
        if (key == "msaa") axes.msaa.push_back(positiveInt(key, v, 16));
        if (key == "spp") axes.spp.push_back(positiveInt(key, v, 256));
        if (key == "size") {
            glm::ivec2 s;
            parseSize(v, s.x, s.y);
            axes.size.push_back(s);
        }
    }
}

}  // namespace

void addSweepAxes(SweepAxes& axes, const std::vector<std::string>& vary) {
    std::set<std::string> seen;
    for (const std::string& v : vary) addAxis(axes, v, seen);
}

}  // namespace shadediff::pipeline
