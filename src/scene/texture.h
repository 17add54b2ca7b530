// Textures (map_Kd): images in linear RGBA, sampled the same way by both
// renderers. The convention, stated once:
// - (u, v) as OBJ has them: u to the right, v up; the image's row 0 is its
//   top, so row j covers v in [1 - (j+1)/H, 1 - j/H].
// - texel (i, j) has its centre at u = (i + 0.5) / W, v = 1 - (j + 0.5) / H
//   (GL's convention for a texture uploaded top row first, sampled at
//   (u, 1 - v)).
// - bilinear filtering between the four nearest texel centres, repeat wrap
//   in both directions, no mipmaps: both renderers compute exactly
//   sampleBilinear() (src/shading/model.h), the text of src/shading/texture.glsl (the
//   rasterizer compiles the same text as GLSL, with texelFetch).
// - the texel multiplies Kd (MTL: "the Kd value is multiplied by the
//   texture"); Ka and Ks are not textured; the texture's alpha is not used.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace shadediff {

struct Texture {
    std::string file;  // where it was read from ("builtin:..." for built-in files)
    int width = 0, height = 0;
    std::vector<glm::vec4> texels;  // linear RGBA, row-major, row 0 at the top
};

// Reads any image OpenImageIO reads (PNG, BMP, JPEG, EXR, TGA...), from disk
// or a built-in path; 8-bit files are sRGB-decoded to linear. Throws
// Error(BadInput) "cannot read PATH: reason".
Texture loadTexture(const std::string& path);

// Procedural textures the project makes itself (built-in scenes, tests):
// "earth" (continents from value noise, oceans, ice caps; equirectangular,
// u = longitude), "checker" (8 x 8 squares), "uv-grid" (u in red, v in
// green, a grid every 1/8). Linear RGBA, width x height. Throws
// Error(Usage) for an unknown name.
Texture proceduralTexture(const std::string& name, int width, int height);
const std::vector<std::string>& proceduralTextureNames();

// Writes a texture as an 8-bit sRGB image by extension (.bmp, .png, ...),
// atomically.
void writeTexture(const Texture& t, const std::string& path);

}  // namespace shadediff
