// Scene files (JSON, version 1; src/load/scene.schema.json, docs/scene-format.md):
// parse, validate against the schema, check what a schema cannot say, build
// every object's world-space mesh.
#pragma once

#include <cstdint>
#include <string>

#include "src/scene/scene.h"

namespace shadediff {

// Resource limits (docs/scene-format.md, "Limits"). Each is a LoadOptions
// field; the CLI reads overrides from the environment (withEnvironmentLimits).

// Default LoadOptions::maxImagePixels: 16384 x 16384, the largest square the
// schema allowed before the limit became a setting.
inline constexpr std::uint64_t kDefaultMaxImagePixels = std::uint64_t(16384) * 16384;

// Estimated peak bytes of loading and rendering once, per triangle and per
// image pixel, whichever renderer runs (the larger of the two). Measured as
// peak RSS (/usr/bin/time %M) over a small-scene baseline, 2026-12-13:
// a sphere of 16.8 M triangles took 147 bytes a triangle to ray trace (scene
// mesh + Embree buffers and BVH) and 76 to rasterize (llvmpipe); a 1000 x 1000
// grid OBJ (2 M triangles, shared vertices) 283 (its text and tinyobjloader's
// arrays are held while it loads); a 2048 x 2048 image 93 bytes a pixel ray
// traced, 102 rasterized, 197 rasterized with msaa 4. Rounded up by a
// quarter or more; msaa 8 and 16 need more than kBytesPerPixel.
inline constexpr std::uint64_t kBytesPerTriangle = 200;
inline constexpr std::uint64_t kBytesPerObjTriangle = 400;
inline constexpr std::uint64_t kBytesPerPixel = 250;

// How a scene is built from its file, beyond what the file says.
struct LoadOptions {
    // The tessellation knob: multiplies every procedural primitive's
    // tessellation count (sphere segments and rings, plane subdivisions,
    // cylinder and torus segments and rings, teapot level), each rounded to the
    // nearest integer and kept at its minimum (sphere 3 x 2, torus 3 x 3,
    // cylinder 3, plane and teapot 1). 1 = as written; > 0. Meshes from OBJ
    // files and cubes are not affected.
    double tessellation = 1.0;
    // Most pixels (width x height) the scene's image may have; more is
    // Error(BadInput) at /image/width naming the limit. >= 1. The CLI checks
    // --size against it too. Environment: SHADEDIFF_MAX_IMAGE_PIXELS.
    std::uint64_t maxImagePixels = kDefaultMaxImagePixels;
    // Most bytes the scene may need, estimated as triangles x kBytesPerTriangle
    // (kBytesPerObjTriangle for OBJ meshes) + image pixels x kBytesPerPixel,
    // checked object by object before its mesh is allocated (an OBJ after a
    // scan that counts its faces): more is Error(BadInput) at the object,
    // never std::bad_alloc or the OOM killer. 0: the memory available when the
    // scene is loaded (availableMemoryBytes(), src/util/memory.h). Environment:
    // SHADEDIFF_MAX_MEMORY.
    std::uint64_t maxMemoryBytes = 0;
};

// `base` with the limits the environment sets, where it sets them:
// SHADEDIFF_MAX_IMAGE_PIXELS=N (pixels, >= 1) and SHADEDIFF_MAX_MEMORY=N[K|M|G|T]
// (bytes; the suffixes are powers of 1024; 0 = the memory available). Throws
// Error(Usage) naming the variable and its value when it is not such a number.
LoadOptions withEnvironmentLimits(LoadOptions base = {});

// What is wrong with a width x height image under the memory limit of
// `options` (its pixels alone, kBytesPerPixel each): "a W x H image needs
// about X (...), more than the limit of Y; set SHADEDIFF_MAX_MEMORY ...", or
// "" when it fits. What the scene loader says at /image/width, and the CLI
// at --size before it loads anything.
std::string imageMemoryProblem(int width, int height, const LoadOptions& options);

// `path`: a disk path or a "builtin:" path (files.h). Throws Error(BadInput)
// with file, line and column of the first problem; warnings go to
// Scene::warnings. A model file (an extension modelFormatOf knows: .obj,
// .ply, .stl, .gltf, .glb) loads as the scene modelSceneText(path, its file
// name) describes, with Scene::file the model; its errors name the model.
Scene loadScene(const std::string& path, const LoadOptions& options = {});

// The same from text already in memory; `path` names it in messages and
// anchors relative paths.
Scene loadSceneFromText(const std::string& path, const std::string& text,
                        const LoadOptions& options = {});

// The scene file (JSON) shadediff builds for a bare model at `modelPath`
// (docs/scene-format.md, "Model files as scenes"): the model as its one mesh
// object (named after the file's stem) with its own materials, the default
// image, `"camera": {"frame": "all"}` and `"lights": "rig"`. `file` is the
// model's path as the scene names it (relative to where the text will be
// read, or absolute). With `resolved` (that scene, loaded), the camera and
// the lights are written as numbers instead, which load back to the same
// floats: shadediff scene from MODEL.
std::string modelSceneText(const std::string& modelPath, const std::string& file,
                           const Scene* resolved = nullptr);

// `count` scaled by the tessellation knob: round(count * factor), at least `minimum`.
int scaledTessellation(int count, double factor, int minimum);

// Most triangles one object may have (memory guard: about 3 GiB of mesh).
inline constexpr std::size_t kMaxObjectTriangles = std::size_t(1) << 26;

}  // namespace shadediff
