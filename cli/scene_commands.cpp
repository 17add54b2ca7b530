// shadediff scenes, check, scene from|show, camera and texture: scenes and
// what they are made of, for people and for other renderers.
#include "cli/commands.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "report/camera_json.h"
#include "report/scene_json.h"
#include "src/load/scene_loader.h"
#include "src/mesh/model_loader.h"
#include "src/scene/texture.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::cli {
namespace {

// The terminal's width on stdout, or 100 columns when it is not a terminal.
int outputColumns() {
    winsize w{};
    if (isatty(STDOUT_FILENO) && ioctl(STDOUT_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col >= 40)
        return w.ws_col;
    return 100;
}

// JSON text on stdout; exit 4 when stdout cannot take it.
int printJson(const nlohmann::ordered_json& j) {
    std::fputs((j.dump(2) + "\n").c_str(), stdout);
    return std::fflush(stdout) == 0 ? 0 : 4;
}

int listScenes(bool asJson) {
    if (asJson) return printJson(report::builtinScenesJson());
    std::fputs(report::builtinScenesText(std::size_t(outputColumns())).c_str(), stdout);
    return 0;
}

int checkScene(const std::string& arg, bool asJson) {
    Scene s = loadSceneArgument(arg);
    if (asJson) return printJson(report::checkJson(s));
    std::fputs(report::checkText(s).c_str(), stdout);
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
    add(check, pipeline::options::kCheckJson, *checkAsJson);
    out.emplace_back(check, [scene, checkAsJson] { return checkScene(*scene, *checkAsJson); });

    CLI::App* sceneCmd = app.add_subcommand("scene", "Scene files from other things");
    sceneCmd->require_subcommand(1);
    CLI::App* from = sceneCmd->add_subcommand(
        "from", "Print the scene built for a model file (OBJ, PLY, STL, glTF, GLB) as JSON");
    auto model = std::make_shared<std::string>();
    auto recipe = std::make_shared<bool>(false);
    from->add_option("MODEL", *model, "Model file")->required();
    add(from, pipeline::options::kRecipe, *recipe);
    CLI::App* show = sceneCmd->add_subcommand(
        "show", "Print a built-in scene's JSON, a template to start a scene file from");
    auto shown = std::make_shared<std::string>();
    show->add_option("NAME", *shown, "Built-in scene name (shadediff scenes lists them)")
        ->required();
    out.emplace_back(sceneCmd, [model, recipe, show, shown] {
        if (show->parsed()) {
            std::fputs(report::builtinSceneText(*shown).c_str(), stdout);
            return std::fflush(stdout) == 0 ? 0 : 4;
        }
        return sceneFrom(*model, *recipe);
    });
    return out;
}

// shadediff camera SCENE [--size WxH] [-o FILE]: the view as matrices and
// conventions (JSON, report/camera_json.h) for other renderers.
std::vector<Command> registerCameraCommands(CLI::App& app) {
    struct Args {
        std::string scene, size, output = "-";
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "camera", "Print the scene's view as matrices and pixel conventions (JSON)");
    cmd->add_option("SCENE", a->scene, "Scene file or built-in scene name")->required();
    cmd->add_option("--size", a->size, "Image size WxH (default: the scene's)");
    cmd->add_option("-o,--output", a->output, "Output file ('-': stdout)")->default_str("-");
    return {{cmd, [a] {
                 const Scene scene = loadSceneArgument(a->scene);
                 int w = scene.image.width, h = scene.image.height;
                 if (!a->size.empty()) parseSize(a->size, w, h);
                 writeOutput(a->output, report::cameraJson(scene, w, h));
                 return 0;
             }}};
}

// shadediff texture: the procedural textures of src/scene/texture.h as
// image files (the built-in Earth scene's ColorMap.bmp is made by it).
std::vector<Command> registerTextureCommands(CLI::App& app) {
    struct Args {
        std::string name, output, size = "512x256";
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "texture", "Write a procedural texture (earth, checker, uv-grid) as an 8-bit sRGB image");
    cmd->add_option("NAME", a->name, "earth, checker or uv-grid")
        ->required()
        ->check(CLI::IsMember(proceduralTextureNames()));
    add(cmd, pipeline::options::kTextureOutput, a->output)->required();
    cmd->add_option("--size", a->size, "WxH")->default_str("512x256");
    return {{cmd, [a] {
                 int w = 0, h = 0;
                 parseSize(a->size, w, h);
                 checkWritableLocation(a->output);
                 writeTexture(proceduralTexture(a->name, w, h), a->output);
                 std::printf("texture %s %dx%d: %s\n", a->name.c_str(), w, h, a->output.c_str());
                 return 0;
             }}};
}

}  // namespace shadediff::cli
