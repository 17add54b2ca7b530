#include "cli/scene_commands.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/scene_json.h"
#include "src/error.h"
#include "src/files.h"
#include "src/model_loader.h"
#include "src/scene_loader.h"

namespace shadediff::cli {
namespace {

std::string fmt(glm::vec3 v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v.x, v.y, v.z);
    return buf;
}

// The terminal's width on stdout, or 100 columns when it is not a terminal.
int outputColumns() {
    winsize w{};
    if (isatty(STDOUT_FILENO) && ioctl(STDOUT_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col >= 40)
        return w.ws_col;
    return 100;
}

// `text` broken at spaces into lines of at most `columns`, every line after
// the first indented by `indent` (a word longer than a line stands alone).
std::string wrap(const std::string& text, std::size_t indent, std::size_t columns) {
    std::string out, line;
    std::istringstream words(text);
    const std::size_t room = columns > indent + 20 ? columns - indent : 20;
    for (std::string word; words >> word;) {
        if (!line.empty() && line.size() + 1 + word.size() > room) {
            out += line + "\n" + std::string(indent, ' ');
            line.clear();
        }
        line += (line.empty() ? "" : " ") + word;
    }
    return out + line;
}

// JSON text on stdout; exit 4 when stdout cannot take it.
int printJson(const nlohmann::ordered_json& j) {
    std::fputs((j.dump(2) + "\n").c_str(), stdout);
    return std::fflush(stdout) == 0 ? 0 : 4;
}

int listScenes(bool asJson) {
    if (asJson) return printJson(builtinScenesJson());
    std::size_t width = 0;
    std::vector<std::pair<std::string, std::string>> rows;
    for (const BuiltinScene& s : builtinScenes()) {
        Scene scene = loadScene(s.path);
        rows.emplace_back(s.name, scene.description);
        width = std::max(width, s.name.size());
    }
    const std::size_t columns = std::size_t(outputColumns());
    for (const auto& [name, description] : rows)
        std::printf("%-*s  %s\n", int(width), name.c_str(),
                    wrap(description, width + 2, columns).c_str());
    return 0;
}

const char* lightName(LightType t) {
    return t == LightType::Point ? "point" : t == LightType::Directional ? "directional" : "spot";
}

int checkScene(const std::string& arg, bool asJson) {
    Scene s = loadSceneArgument(arg);
    if (asJson) return printJson(checkJson(s));
    std::printf("scene %s (%s)\n", s.name.c_str(), s.file.c_str());
    if (!s.description.empty()) std::printf("  %s\n", s.description.c_str());
    const Camera& c = s.camera;
    std::printf("image %dx%d, background %s\n", s.image.width, s.image.height,
                fmt(s.image.background).c_str());
    std::printf("camera at %s looking at %s, up %s, fov_y %g deg, near %g, far %g\n",
                fmt(c.position).c_str(), fmt(c.target).c_str(), fmt(c.up).c_str(), c.fovYDeg,
                c.near, c.far);
    std::printf("render %s shading, %s reflection, spp %d, msaa %d, %s\n",
                toString(s.render.shading), toString(s.render.reflection), s.render.spp,
                s.render.msaa, s.render.twoSided ? "two-sided" : "one-sided");
    std::printf("lights %zu, ambient %s\n", s.lights.size(), fmt(s.ambient).c_str());
    for (std::size_t i = 0; i < s.lights.size(); ++i) {
        const Light& l = s.lights[i];
        std::printf("  [%zu] %-11s", i, lightName(l.type));
        if (l.type != LightType::Directional) std::printf(" at %s", fmt(l.position).c_str());
        if (l.type != LightType::Point) std::printf(" towards %s", fmt(l.direction).c_str());
        std::printf(", Id %s, Is %s", fmt(l.diffuse).c_str(), fmt(l.specular).c_str());
        if (l.type != LightType::Directional)
            std::printf(", attenuation %s", fmt(l.attenuation).c_str());
        if (l.type == LightType::Spot) {
            std::printf(", cutoff %g deg", l.cutoffDeg);
            if (l.falloff == SpotFalloff::Smoothstep) std::printf(", inner %g deg", l.innerDeg);
            if (l.falloff == SpotFalloff::Exponent) std::printf(", exponent %g", l.exponent);
        }
        std::printf("\n");
    }
    std::printf("materials %zu\n", s.materials.size());
    for (const Material& m : s.materials) {
        std::printf("  %-20s ka %s kd %s ks %s ns %g roughness %g d %g illum %d%s%s\n",
                    m.name.c_str(), fmt(m.ka).c_str(), fmt(m.kd).c_str(), fmt(m.ks).c_str(), m.ns,
                    m.roughness, m.d, m.illum, m.mapKd.empty() ? "" : " map_kd ", m.mapKd.c_str());
    }
    std::printf("objects %zu, triangles %zu\n", s.objects.size(), s.triangleCount());
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
        const Object& o = s.objects[i];
        std::printf("  [%zu] %-8s %-16s %8zu triangles %7zu vertices", i, toString(o.type),
                    o.name.c_str(), o.mesh.triangles.size(), o.mesh.positions.size());
        if (o.exact && o.exact->kind == ExactKind::Sphere)
            std::printf(", analytic r %g", o.exact->radius);
        if (!o.file.empty()) std::printf(", %s", o.file.c_str());
        std::printf("\n");
    }
    Bounds b = bounds(s);
    if (!b.empty()) std::printf("bounds %s .. %s\n", fmt(b.min).c_str(), fmt(b.max).c_str());
    if (!s.warnings.empty()) std::printf("warnings %zu (on stderr)\n", s.warnings.size());
    return 0;
}

// `scene from MODEL`: the scene a bare model gets, as JSON on stdout, the
// model named by its absolute path so the text works from any folder.
int sceneFrom(const std::string& model, bool recipe) {
    if (!modelFormatOf(model))
        throw Error(ExitCode::BadInput,
                    "scene from: \"" + model + "\" is not a model file (" + kModelExtensions + ")");
    const Scene scene = loadSceneArgument(model);
    const std::string file =
        isBuiltinPath(model) ? model : std::filesystem::absolute(model).lexically_normal().string();
    std::fputs(modelSceneText(model, file, recipe ? nullptr : &scene).c_str(), stdout);
    return std::fflush(stdout) == 0 ? 0 : 4;
}

}  // namespace

std::vector<Command> registerSceneCommands(CLI::App& app) {
    std::vector<Command> out;
    CLI::App* scenes = app.add_subcommand("scenes", "List the built-in scenes");
    auto scenesJson = std::make_shared<bool>(false);
    scenes->add_flag("--json", *scenesJson, "As JSON: [{name, description, path}]");
    out.emplace_back(scenes, [scenesJson] { return listScenes(*scenesJson); });

    CLI::App* check = app.add_subcommand("check",
                                         "Validate a scene; print its objects, "
                                         "triangles, lights and materials");
    auto scene = std::make_shared<std::string>();
    check->add_option("SCENE", *scene, kSceneArgumentHelp)->required();
    auto checkAsJson = std::make_shared<bool>(false);
    check->add_flag("--json", *checkAsJson,
                    "As JSON (schema shadediff-check/1); loader warnings still go to stderr");
    out.emplace_back(check, [scene, checkAsJson] { return checkScene(*scene, *checkAsJson); });

    CLI::App* sceneCmd = app.add_subcommand("scene", "Scene files from other things");
    sceneCmd->require_subcommand(1);
    CLI::App* from = sceneCmd->add_subcommand(
        "from", "Print the scene built for a model file (OBJ, PLY, STL, glTF, GLB) as JSON");
    auto model = std::make_shared<std::string>();
    auto recipe = std::make_shared<bool>(false);
    from->add_option("MODEL", *model, "Model file")->required();
    from->add_flag("--recipe", *recipe,
                   "Write \"camera\": {\"frame\": \"all\"} and \"lights\": \"rig\" instead of "
                   "the computed camera and lights");
    CLI::App* show = sceneCmd->add_subcommand(
        "show", "Print a built-in scene's JSON, a template to start a scene file from");
    auto shown = std::make_shared<std::string>();
    show->add_option("NAME", *shown, "Built-in scene name (shadediff scenes lists them)")
        ->required();
    out.emplace_back(sceneCmd, [model, recipe, show, shown] {
        if (show->parsed()) {
            std::fputs(builtinSceneText(*shown).c_str(), stdout);
            return std::fflush(stdout) == 0 ? 0 : 4;
        }
        return sceneFrom(*model, *recipe);
    });
    return out;
}

}  // namespace shadediff::cli
