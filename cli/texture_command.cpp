// shadediff texture: the procedural textures of src/texture.h as image files
// (the built-in Earth scene's ColorMap.bmp is made by this command).
#include "cli/texture_command.h"

#include <cstdio>
#include <memory>

#include "src/error.h"
#include "src/files.h"
#include "src/texture.h"

namespace shadediff::cli {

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
    cmd->add_option("-o,--output", a->output, "Image file; the format by extension (.bmp, .png...)")
        ->required();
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
