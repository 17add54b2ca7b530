// Texture sampling (map_Kd) and the textured flat/gouraud colour, written
// once for both renderers, like model.glsl: valid GLSL 4.50 and C++ with GLM.
// The convention is stated in src/scene/texture.h: texel centres at
// ((i + 1/2) / W, 1 - (j + 1/2) / H), bilinear between the four nearest
// centres, repeat wrap, no mipmaps, float precision on both sides.
//
// The host provides the texture handle and two hooks:
//   SD_TEXTURE                 the handle's type (C++: const Texture*;
//                              GLSL: int, the index of a sampler)
//   SD_TEXEL(t, i, j)          texel (i, j) as vec4, row 0 at the image's top
//   SD_TEXTURE_SIZE(t)         ivec2(width, height)

// i mod n in [0, n), for any finite i (floats beyond 2^24 lose texels, as
// the GPU's do).
SD_INLINE int sdWrap(float i, int n) {
    float m = i - float(n) * floor(i / float(n));
    return min(int(m), n - 1);
}

// The texel at (u, v) (v up), bilinear, repeat wrap.
SD_INLINE vec4 sampleTexture(SD_TEXTURE t, vec2 uv) {
    ivec2 size = SD_TEXTURE_SIZE(t);
    float x = uv.x * float(size.x) - 0.5f;
    float y = (1.0f - uv.y) * float(size.y) - 0.5f;
    float x0 = floor(x);
    float y0 = floor(y);
    float fx = x - x0;
    float fy = y - y0;
    int i0 = sdWrap(x0, size.x);
    int i1 = sdWrap(x0 + 1.0f, size.x);
    int j0 = sdWrap(y0, size.y);
    int j1 = sdWrap(y0 + 1.0f, size.y);
    vec4 top = mix(SD_TEXEL(t, i0, j0), SD_TEXEL(t, i1, j0), fx);
    vec4 bottom = mix(SD_TEXEL(t, i0, j1), SD_TEXEL(t, i1, j1), fx);
    return mix(top, bottom, fy);
}

// Flat and gouraud shading on a textured material: the model runs at the
// centroid or the vertices, where no texel is known, so it runs twice, once
// with the material's kd (`full`) and once with kd = 0 (`rest`), and each
// pixel takes rest + texel * (full - rest). Exact, because the model is
// linear in kd (OpenGL's separate specular colour).
SD_INLINE vec3 texturedColour(vec3 rest, vec3 full, vec3 texel) {
    return rest + texel * (full - rest);
}
