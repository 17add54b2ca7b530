// shadediff::pipeline — the bindings file of `shadediff validate --bindings`
// (schema shadediff-bindings/1, docs/shader-interface.md): a complete GLSL
// program's own names (attributes, output, uniforms) mapped to shadediff's
// quantities, read and checked with FILE:LINE:COL errors like scene files.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "raster/bound_program.h"
#include "src/scene/scene.h"

namespace shadediff::pipeline {

struct Bindings {
    std::string file;  // the bindings file
    // "vertex" and "fragment", resolved relative to the bindings file's
    // folder; empty when the file does not name them.
    std::string vertexFile, fragmentFile;
    std::string vertexName, fragmentName;  // as written: a submission folder holds these
    Shading shading = Shading::Phong;      // phong: lighting per fragment; gouraud: per vertex
    std::optional<Reflection> reflection;  // the model the program implements; unset: the scene's
    std::vector<LightType> supports;       // the light types the program handles (default all)
    raster::BoundProgram program;          // names and quantities; no GLSL text yet
};

// Parses and checks `text`, the contents of `path`. Throws Error(BadInput)
// at FILE:LINE:COL: invalid JSON, a key or value the schema refuses, an
// unknown quantity, a per-light quantity without its light ([] or an index)
// or [] on one side only, naming both the program's name and the quantity.
Bindings parseBindings(const std::string& path, const std::string& text);
Bindings loadBindings(const std::string& path);  // reads the file, then parseBindings

// The program with its stages' text: `vertex` / `fragment` when not empty
// (the command line's --vertex / --fragment), else the bindings' files.
// Throws Error(BadInput) when a stage is named nowhere or cannot be read.
raster::BoundProgram loadProgram(const Bindings& b, const std::string& vertex = {},
                                 const std::string& fragment = {});

// The light types of a scene `supports` lacks, in words for a probe not
// run: "your program handles point lights only"; empty when it has them all.
std::string unsupportedLights(const std::vector<LightType>& supports,
                              const std::vector<Light>& lights);

}  // namespace shadediff::pipeline
