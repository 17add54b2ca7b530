// Newell's teapot (primitives.h): the 32 bicubic Bezier patches of the classic data set, each
// evaluated on its own (t+1) x (t+1) grid of parameters.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "src/scene/primitives.h"
#include "src/util/error.h"

namespace shadediff {
namespace {

// A 3-vector usable in constant expressions (glm's is not), double precision.
struct Vec3d {
    double x = 0.0, y = 0.0, z = 0.0;
};
constexpr Vec3d operator+(const Vec3d& a, const Vec3d& b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
constexpr Vec3d operator-(const Vec3d& a, const Vec3d& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
constexpr Vec3d operator-(const Vec3d& a) { return {-a.x, -a.y, -a.z}; }
constexpr Vec3d operator*(double s, const Vec3d& a) { return {s * a.x, s * a.y, s * a.z}; }
constexpr double dot(const Vec3d& a, const Vec3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3d cross(const Vec3d& a, const Vec3d& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr bool operator==(const Vec3d& a, const Vec3d& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
}

// The Utah teapot: Martin Newell, University of Utah, 1975, as published in the classic table of
// 306 control points and 32 bicubic Bezier patches (the "teaset" data, e.g. as distributed in
// sjbaker.org/teapot/teaset.tgz); the last four patches, the bottom, are a later addition
// (attributed to Frank Crow). Numbers copied exactly; patch indices here are 0-based.
//
// Data space: Z up, the lid's axis is the Z axis, spout towards +X, units as published (the teapot
// is 3.15 high). Points 204, 205, 215 and 222 (the lid top offset by 0.002) are used by no patch;
// they are kept so that the indices match the published table.
// clang-format off
constexpr std::array<Vec3d, 306> kControlPoints = {{
    {1.4, 0.0, 2.4}, {1.4, -0.784, 2.4}, {0.784, -1.4, 2.4},  // 0
    {0.0, -1.4, 2.4}, {1.3375, 0.0, 2.53125}, {1.3375, -0.749, 2.53125},  // 3
    {0.749, -1.3375, 2.53125}, {0.0, -1.3375, 2.53125}, {1.4375, 0.0, 2.53125},  // 6
    {1.4375, -0.805, 2.53125}, {0.805, -1.4375, 2.53125}, {0.0, -1.4375, 2.53125},  // 9
    {1.5, 0.0, 2.4}, {1.5, -0.84, 2.4}, {0.84, -1.5, 2.4},  // 12
    {0.0, -1.5, 2.4}, {-0.784, -1.4, 2.4}, {-1.4, -0.784, 2.4},  // 15
    {-1.4, 0.0, 2.4}, {-0.749, -1.3375, 2.53125}, {-1.3375, -0.749, 2.53125},  // 18
    {-1.3375, 0.0, 2.53125}, {-0.805, -1.4375, 2.53125}, {-1.4375, -0.805, 2.53125},  // 21
    {-1.4375, 0.0, 2.53125}, {-0.84, -1.5, 2.4}, {-1.5, -0.84, 2.4},  // 24
    {-1.5, 0.0, 2.4}, {-1.4, 0.784, 2.4}, {-0.784, 1.4, 2.4},  // 27
    {0.0, 1.4, 2.4}, {-1.3375, 0.749, 2.53125}, {-0.749, 1.3375, 2.53125},  // 30
    {0.0, 1.3375, 2.53125}, {-1.4375, 0.805, 2.53125}, {-0.805, 1.4375, 2.53125},  // 33
    {0.0, 1.4375, 2.53125}, {-1.5, 0.84, 2.4}, {-0.84, 1.5, 2.4},  // 36
    {0.0, 1.5, 2.4}, {0.784, 1.4, 2.4}, {1.4, 0.784, 2.4},  // 39
    {0.749, 1.3375, 2.53125}, {1.3375, 0.749, 2.53125}, {0.805, 1.4375, 2.53125},  // 42
    {1.4375, 0.805, 2.53125}, {0.84, 1.5, 2.4}, {1.5, 0.84, 2.4},  // 45
    {1.75, 0.0, 1.875}, {1.75, -0.98, 1.875}, {0.98, -1.75, 1.875},  // 48
    {0.0, -1.75, 1.875}, {2.0, 0.0, 1.35}, {2.0, -1.12, 1.35},  // 51
    {1.12, -2.0, 1.35}, {0.0, -2.0, 1.35}, {2.0, 0.0, 0.9},  // 54
    {2.0, -1.12, 0.9}, {1.12, -2.0, 0.9}, {0.0, -2.0, 0.9},  // 57
    {-0.98, -1.75, 1.875}, {-1.75, -0.98, 1.875}, {-1.75, 0.0, 1.875},  // 60
    {-1.12, -2.0, 1.35}, {-2.0, -1.12, 1.35}, {-2.0, 0.0, 1.35},  // 63
    {-1.12, -2.0, 0.9}, {-2.0, -1.12, 0.9}, {-2.0, 0.0, 0.9},  // 66
    {-1.75, 0.98, 1.875}, {-0.98, 1.75, 1.875}, {0.0, 1.75, 1.875},  // 69
    {-2.0, 1.12, 1.35}, {-1.12, 2.0, 1.35}, {0.0, 2.0, 1.35},  // 72
    {-2.0, 1.12, 0.9}, {-1.12, 2.0, 0.9}, {0.0, 2.0, 0.9},  // 75
    {0.98, 1.75, 1.875}, {1.75, 0.98, 1.875}, {1.12, 2.0, 1.35},  // 78
    {2.0, 1.12, 1.35}, {1.12, 2.0, 0.9}, {2.0, 1.12, 0.9},  // 81
    {2.0, 0.0, 0.45}, {2.0, -1.12, 0.45}, {1.12, -2.0, 0.45},  // 84
    {0.0, -2.0, 0.45}, {1.5, 0.0, 0.225}, {1.5, -0.84, 0.225},  // 87
    {0.84, -1.5, 0.225}, {0.0, -1.5, 0.225}, {1.5, 0.0, 0.15},  // 90
    {1.5, -0.84, 0.15}, {0.84, -1.5, 0.15}, {0.0, -1.5, 0.15},  // 93
    {-1.12, -2.0, 0.45}, {-2.0, -1.12, 0.45}, {-2.0, 0.0, 0.45},  // 96
    {-0.84, -1.5, 0.225}, {-1.5, -0.84, 0.225}, {-1.5, 0.0, 0.225},  // 99
    {-0.84, -1.5, 0.15}, {-1.5, -0.84, 0.15}, {-1.5, 0.0, 0.15},  // 102
    {-2.0, 1.12, 0.45}, {-1.12, 2.0, 0.45}, {0.0, 2.0, 0.45},  // 105
    {-1.5, 0.84, 0.225}, {-0.84, 1.5, 0.225}, {0.0, 1.5, 0.225},  // 108
    {-1.5, 0.84, 0.15}, {-0.84, 1.5, 0.15}, {0.0, 1.5, 0.15},  // 111
    {1.12, 2.0, 0.45}, {2.0, 1.12, 0.45}, {0.84, 1.5, 0.225},  // 114
    {1.5, 0.84, 0.225}, {0.84, 1.5, 0.15}, {1.5, 0.84, 0.15},  // 117
    {-1.6, 0.0, 2.025}, {-1.6, -0.3, 2.025}, {-1.5, -0.3, 2.25},  // 120
    {-1.5, 0.0, 2.25}, {-2.3, 0.0, 2.025}, {-2.3, -0.3, 2.025},  // 123
    {-2.5, -0.3, 2.25}, {-2.5, 0.0, 2.25}, {-2.7, 0.0, 2.025},  // 126
    {-2.7, -0.3, 2.025}, {-3.0, -0.3, 2.25}, {-3.0, 0.0, 2.25},  // 129
    {-2.7, 0.0, 1.8}, {-2.7, -0.3, 1.8}, {-3.0, -0.3, 1.8},  // 132
    {-3.0, 0.0, 1.8}, {-1.5, 0.3, 2.25}, {-1.6, 0.3, 2.025},  // 135
    {-2.5, 0.3, 2.25}, {-2.3, 0.3, 2.025}, {-3.0, 0.3, 2.25},  // 138
    {-2.7, 0.3, 2.025}, {-3.0, 0.3, 1.8}, {-2.7, 0.3, 1.8},  // 141
    {-2.7, 0.0, 1.575}, {-2.7, -0.3, 1.575}, {-3.0, -0.3, 1.35},  // 144
    {-3.0, 0.0, 1.35}, {-2.5, 0.0, 1.125}, {-2.5, -0.3, 1.125},  // 147
    {-2.65, -0.3, 0.9375}, {-2.65, 0.0, 0.9375}, {-2.0, -0.3, 0.9},  // 150
    {-1.9, -0.3, 0.6}, {-1.9, 0.0, 0.6}, {-3.0, 0.3, 1.35},  // 153
    {-2.7, 0.3, 1.575}, {-2.65, 0.3, 0.9375}, {-2.5, 0.3, 1.125},  // 156
    {-1.9, 0.3, 0.6}, {-2.0, 0.3, 0.9}, {1.7, 0.0, 1.425},  // 159
    {1.7, -0.66, 1.425}, {1.7, -0.66, 0.6}, {1.7, 0.0, 0.6},  // 162
    {2.6, 0.0, 1.425}, {2.6, -0.66, 1.425}, {3.1, -0.66, 0.825},  // 165
    {3.1, 0.0, 0.825}, {2.3, 0.0, 2.1}, {2.3, -0.25, 2.1},  // 168
    {2.4, -0.25, 2.025}, {2.4, 0.0, 2.025}, {2.7, 0.0, 2.4},  // 171
    {2.7, -0.25, 2.4}, {3.3, -0.25, 2.4}, {3.3, 0.0, 2.4},  // 174
    {1.7, 0.66, 0.6}, {1.7, 0.66, 1.425}, {3.1, 0.66, 0.825},  // 177
    {2.6, 0.66, 1.425}, {2.4, 0.25, 2.025}, {2.3, 0.25, 2.1},  // 180
    {3.3, 0.25, 2.4}, {2.7, 0.25, 2.4}, {2.8, 0.0, 2.475},  // 183
    {2.8, -0.25, 2.475}, {3.525, -0.25, 2.49375}, {3.525, 0.0, 2.49375},  // 186
    {2.9, 0.0, 2.475}, {2.9, -0.15, 2.475}, {3.45, -0.15, 2.5125},  // 189
    {3.45, 0.0, 2.5125}, {2.8, 0.0, 2.4}, {2.8, -0.15, 2.4},  // 192
    {3.2, -0.15, 2.4}, {3.2, 0.0, 2.4}, {3.525, 0.25, 2.49375},  // 195
    {2.8, 0.25, 2.475}, {3.45, 0.15, 2.5125}, {2.9, 0.15, 2.475},  // 198
    {3.2, 0.15, 2.4}, {2.8, 0.15, 2.4}, {0.0, 0.0, 3.15},  // 201
    {0.0, -0.002, 3.15}, {0.002, 0.0, 3.15}, {0.8, 0.0, 3.15},  // 204
    {0.8, -0.45, 3.15}, {0.45, -0.8, 3.15}, {0.0, -0.8, 3.15},  // 207
    {0.0, 0.0, 2.85}, {0.2, 0.0, 2.7}, {0.2, -0.112, 2.7},  // 210
    {0.112, -0.2, 2.7}, {0.0, -0.2, 2.7}, {-0.002, 0.0, 3.15},  // 213
    {-0.45, -0.8, 3.15}, {-0.8, -0.45, 3.15}, {-0.8, 0.0, 3.15},  // 216
    {-0.112, -0.2, 2.7}, {-0.2, -0.112, 2.7}, {-0.2, 0.0, 2.7},  // 219
    {0.0, 0.002, 3.15}, {-0.8, 0.45, 3.15}, {-0.45, 0.8, 3.15},  // 222
    {0.0, 0.8, 3.15}, {-0.2, 0.112, 2.7}, {-0.112, 0.2, 2.7},  // 225
    {0.0, 0.2, 2.7}, {0.45, 0.8, 3.15}, {0.8, 0.45, 3.15},  // 228
    {0.112, 0.2, 2.7}, {0.2, 0.112, 2.7}, {0.4, 0.0, 2.55},  // 231
    {0.4, -0.224, 2.55}, {0.224, -0.4, 2.55}, {0.0, -0.4, 2.55},  // 234
    {1.3, 0.0, 2.55}, {1.3, -0.728, 2.55}, {0.728, -1.3, 2.55},  // 237
    {0.0, -1.3, 2.55}, {1.3, 0.0, 2.4}, {1.3, -0.728, 2.4},  // 240
    {0.728, -1.3, 2.4}, {0.0, -1.3, 2.4}, {-0.224, -0.4, 2.55},  // 243
    {-0.4, -0.224, 2.55}, {-0.4, 0.0, 2.55}, {-0.728, -1.3, 2.55},  // 246
    {-1.3, -0.728, 2.55}, {-1.3, 0.0, 2.55}, {-0.728, -1.3, 2.4},  // 249
    {-1.3, -0.728, 2.4}, {-1.3, 0.0, 2.4}, {-0.4, 0.224, 2.55},  // 252
    {-0.224, 0.4, 2.55}, {0.0, 0.4, 2.55}, {-1.3, 0.728, 2.55},  // 255
    {-0.728, 1.3, 2.55}, {0.0, 1.3, 2.55}, {-1.3, 0.728, 2.4},  // 258
    {-0.728, 1.3, 2.4}, {0.0, 1.3, 2.4}, {0.224, 0.4, 2.55},  // 261
    {0.4, 0.224, 2.55}, {0.728, 1.3, 2.55}, {1.3, 0.728, 2.55},  // 264
    {0.728, 1.3, 2.4}, {1.3, 0.728, 2.4}, {0.0, 0.0, 0.0},  // 267
    {1.5, 0.0, 0.15}, {1.5, 0.84, 0.15}, {0.84, 1.5, 0.15},  // 270
    {0.0, 1.5, 0.15}, {1.5, 0.0, 0.075}, {1.5, 0.84, 0.075},  // 273
    {0.84, 1.5, 0.075}, {0.0, 1.5, 0.075}, {1.425, 0.0, 0.0},  // 276
    {1.425, 0.798, 0.0}, {0.798, 1.425, 0.0}, {0.0, 1.425, 0.0},  // 279
    {-0.84, 1.5, 0.15}, {-1.5, 0.84, 0.15}, {-1.5, 0.0, 0.15},  // 282
    {-0.84, 1.5, 0.075}, {-1.5, 0.84, 0.075}, {-1.5, 0.0, 0.075},  // 285
    {-0.798, 1.425, 0.0}, {-1.425, 0.798, 0.0}, {-1.425, 0.0, 0.0},  // 288
    {-1.5, -0.84, 0.15}, {-0.84, -1.5, 0.15}, {0.0, -1.5, 0.15},  // 291
    {-1.5, -0.84, 0.075}, {-0.84, -1.5, 0.075}, {0.0, -1.5, 0.075},  // 294
    {-1.425, -0.798, 0.0}, {-0.798, -1.425, 0.0}, {0.0, -1.425, 0.0},  // 297
    {0.84, -1.5, 0.15}, {1.5, -0.84, 0.15}, {0.84, -1.5, 0.075},  // 300
    {1.5, -0.84, 0.075}, {0.798, -1.425, 0.0}, {1.425, -0.798, 0.0},  // 303
}};

// Each patch: 16 indices into kControlPoints, row by row (4 rows of 4).
constexpr std::array<std::array<std::uint16_t, 16>, 32> kPatches = {{
    {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15},  // 0 rim
    {3, 16, 17, 18, 7, 19, 20, 21, 11, 22, 23, 24, 15, 25, 26, 27},  // 1 rim
    {18, 28, 29, 30, 21, 31, 32, 33, 24, 34, 35, 36, 27, 37, 38, 39},  // 2 rim
    {30, 40, 41, 0, 33, 42, 43, 4, 36, 44, 45, 8, 39, 46, 47, 12},  // 3 rim
    {12, 13, 14, 15, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59},  // 4 body
    {15, 25, 26, 27, 51, 60, 61, 62, 55, 63, 64, 65, 59, 66, 67, 68},  // 5 body
    {27, 37, 38, 39, 62, 69, 70, 71, 65, 72, 73, 74, 68, 75, 76, 77},  // 6 body
    {39, 46, 47, 12, 71, 78, 79, 48, 74, 80, 81, 52, 77, 82, 83, 56},  // 7 body
    {56, 57, 58, 59, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95},  // 8 body
    {59, 66, 67, 68, 87, 96, 97, 98, 91, 99, 100, 101, 95, 102, 103, 104},  // 9 body
    {68, 75, 76, 77, 98, 105, 106, 107, 101, 108, 109, 110, 104, 111, 112, 113},  // 10 body
    {77, 82, 83, 56, 107, 114, 115, 84, 110, 116, 117, 88, 113, 118, 119, 92},  // 11 body
    {120, 121, 122, 123, 124, 125, 126, 127, 128, 129, 130, 131, 132, 133, 134, 135},  // 12 handle
    {123, 136, 137, 120, 127, 138, 139, 124, 131, 140, 141, 128, 135, 142, 143, 132},  // 13 handle
    {132, 133, 134, 135, 144, 145, 146, 147, 148, 149, 150, 151, 68, 152, 153, 154},  // 14 handle
    {135, 142, 143, 132, 147, 155, 156, 144, 151, 157, 158, 148, 154, 159, 160, 68},  // 15 handle
    {161, 162, 163, 164, 165, 166, 167, 168, 169, 170, 171, 172, 173, 174, 175, 176},  // 16 spout
    {164, 177, 178, 161, 168, 179, 180, 165, 172, 181, 182, 169, 176, 183, 184, 173},  // 17 spout
    {173, 174, 175, 176, 185, 186, 187, 188, 189, 190, 191, 192, 193, 194, 195, 196},  // 18 spout
    {176, 183, 184, 173, 188, 197, 198, 185, 192, 199, 200, 189, 196, 201, 202, 193},  // 19 spout
    {203, 203, 203, 203, 206, 207, 208, 209, 210, 210, 210, 210, 211, 212, 213, 214},  // 20 lid
    {203, 203, 203, 203, 209, 216, 217, 218, 210, 210, 210, 210, 214, 219, 220, 221},  // 21 lid
    {203, 203, 203, 203, 218, 223, 224, 225, 210, 210, 210, 210, 221, 226, 227, 228},  // 22 lid
    {203, 203, 203, 203, 225, 229, 230, 206, 210, 210, 210, 210, 228, 231, 232, 211},  // 23 lid
    {211, 212, 213, 214, 233, 234, 235, 236, 237, 238, 239, 240, 241, 242, 243, 244},  // 24 lid
    {214, 219, 220, 221, 236, 245, 246, 247, 240, 248, 249, 250, 244, 251, 252, 253},  // 25 lid
    {221, 226, 227, 228, 247, 254, 255, 256, 250, 257, 258, 259, 253, 260, 261, 262},  // 26 lid
    {228, 231, 232, 211, 256, 263, 264, 233, 259, 265, 266, 237, 262, 267, 268, 241},  // 27 lid
    {269, 269, 269, 269, 278, 279, 280, 281, 274, 275, 276, 277, 270, 271, 272, 273},  // 28 bottom
    {269, 269, 269, 269, 281, 288, 289, 290, 277, 285, 286, 287, 273, 282, 283, 284},  // 29 bottom
    {269, 269, 269, 269, 290, 297, 298, 299, 287, 294, 295, 296, 284, 291, 292, 293},  // 30 bottom
    {269, 269, 269, 269, 299, 304, 305, 278, 296, 302, 303, 274, 293, 300, 301, 270},  // 31 bottom
}};
// clang-format on

constexpr int kMaxTessellation = 1024;  // 64 * 1024^2 triangles, about 2 GB of mesh

// Data space -> object space (Y up, right-handed): (x, y, z) -> (x, z, -y), a rotation by -90
// degrees about X, so the spout stays towards +X.
constexpr Vec3d toObjectSpace(const Vec3d& p) { return {p.x, p.z, -p.y}; }

// A patch's control net in object space: net[a][b] weighs B_a(u) B_b(v).
using Net = std::array<std::array<Vec3d, 4>, 4>;

// Cubic Bernstein basis B_k(t) = C(3,k) t^k (1-t)^(3-k) and its derivative, t in [0, 1].
struct Cubic {
    std::array<double, 4> b;
    std::array<double, 4> d;
};
constexpr Cubic bernstein(double t) {
    const double s = 1.0 - t;
    return {{s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t},
            {-3.0 * s * s, 3.0 * s * (s - 2.0 * t), 3.0 * t * (2.0 * s - t), 3.0 * t * t}};
}

// The patch at (u, v) in [0, 1]^2: position and the partial derivatives d/du, d/dv, d2/dudv
// (object units per unit of parameter).
struct Sample {
    Vec3d p, du, dv, duv;
};
constexpr Sample evaluate(const Net& net, double u, double v) {
    const Cubic bu = bernstein(u);
    const Cubic bv = bernstein(v);
    Sample s;
    for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) {
            const Vec3d& q = net[a][b];
            s.p = s.p + (bu.b[a] * bv.b[b]) * q;
            s.du = s.du + (bu.d[a] * bv.b[b]) * q;
            s.dv = s.dv + (bu.b[a] * bv.d[b]) * q;
            s.duv = s.duv + (bu.d[a] * bv.d[b]) * q;
        }
    }
    return s;
}

// Orientation. By the divergence theorem the flux of (p - c) out of a closed surface is 3 times its
// volume, for any point c. Each patch is a piece of such a surface; with c on the teapot's axis, in
// its mirror plane, half way up, every one of the 32 patches shows a flux through du x dv whose
// sign is clear (static_assert below), and that sign says whether du x dv points out or in. In the
// data's own order (d/drow x d/dcolumn) all 32 happen to point inwards; orientedNet() decides each
// patch by this test, not by a table, and leaves the published numbers untouched.
constexpr Vec3d kFluxCentre{0.0, 1.575, 0.0};  // object space

struct Flux {
    double value = 0.0;     // flux of (p - kFluxCentre) through du x dv
    double absolute = 0.0;  // the same integral of its absolute value
};
constexpr Flux centreFlux(const Net& net) {
    constexpr int kSamples = 4;  // per parameter, midpoint rule: enough for the sign
    Flux flux;
    for (int i = 0; i < kSamples; ++i) {
        for (int j = 0; j < kSamples; ++j) {
            const Sample s = evaluate(net, (i + 0.5) / kSamples, (j + 0.5) / kSamples);
            const double f = dot(s.p - kFluxCentre, cross(s.du, s.dv));
            flux.value += f;
            flux.absolute += f < 0.0 ? -f : f;
        }
    }
    return flux;
}

// Patch `patch` reparameterised so that du x dv points out of the teapot: v = 1 - (the data's row
// parameter), rising with height on rim, body and lid; u runs along the data's columns (around the
// axis, or around the tube of handle and spout), reversed where the outward side demands it.
// Triangles counter-clockwise in (u, v) are then counter-clockwise seen from outside, and (u, v)
// used as texture coordinates reads unmirrored from outside.
constexpr Net orientedNet(int patch) {
    Net data;  // data[row][column], object space
    for (int k = 0; k < 16; ++k) {
        data[k / 4][k % 4] = toObjectSpace(kControlPoints[kPatches[patch][k]]);
    }
    Net net;  // first try: u along the columns, v against the rows
    for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) net[a][b] = data[3 - b][a];
    }
    if (centreFlux(net).value < 0.0) {  // inward: reverse u
        for (int a = 0; a < 4; ++a) {
            for (int b = 0; b < 4; ++b) net[a][b] = data[3 - b][3 - a];
        }
    }
    return net;
}

constexpr std::array<Net, 32> kNets = [] {
    std::array<Net, 32> nets;
    for (int patch = 0; patch < 32; ++patch) nets[patch] = orientedNet(patch);
    return nets;
}();

constexpr bool allFaceOutwards() {
    for (const Net& net : kNets) {
        const Flux flux = centreFlux(net);
        if (flux.value < 0.1 * flux.absolute) return false;
    }
    return true;
}
static_assert(allFaceOutwards(), "a teapot patch has no clear outward side");

// Edges of a net collapsed to a single point (the lid's top and the bottom's centre: a whole row
// of the data's control points equal). There the derivative along the edge vanishes and du x dv
// with it.
struct Collapsed {
    bool u0 = false, u1 = false, v0 = false, v1 = false;  // the edges u = 0, u = 1, v = 0, v = 1
};
constexpr Collapsed collapsedEdges(const Net& net) {
    Collapsed c;
    c.u0 = net[0][0] == net[0][1] && net[0][0] == net[0][2] && net[0][0] == net[0][3];
    c.u1 = net[3][0] == net[3][1] && net[3][0] == net[3][2] && net[3][0] == net[3][3];
    c.v0 = net[0][0] == net[1][0] && net[0][0] == net[2][0] && net[0][0] == net[3][0];
    c.v1 = net[0][3] == net[1][3] && net[0][3] == net[2][3] && net[0][3] == net[3][3];
    return c;
}

// Outward normal direction (not normalised) at sample s; atU0 .. atV1 say whether s lies on the
// edge u = 0, u = 1, v = 0, v = 1. Inside and on ordinary edges: du x dv. On a collapsed edge, the
// limit of du x dv / |du x dv| from inside the patch, exactly: at v = 0, du ~ v duv, so du x dv ~ v
// (duv x dv); at v = 1, du ~ (v - 1) duv; at u = 0, dv ~ u duv, so du x dv ~ u (du x duv); at u = 1
// likewise with (u - 1). On the teapot these limits are exactly +Y at the lid's top and -Y at the
// bottom's centre (both derivatives there are horizontal).
constexpr Vec3d normalDirection(const Sample& s, const Collapsed& c, bool atU0, bool atU1,
                                bool atV0, bool atV1) {
    if (atV0 && c.v0) return cross(s.duv, s.dv);
    if (atV1 && c.v1) return -cross(s.duv, s.dv);
    if (atU0 && c.u0) return cross(s.du, s.duv);
    if (atU1 && c.u1) return -cross(s.du, s.duv);
    return cross(s.du, s.dv);
}

void checkTessellation(int tessellation) {
    if (tessellation < 1 || tessellation > kMaxTessellation) {
        throw Error(ExitCode::BadInput, "teapot tessellation must be in [1, " +
                                            std::to_string(kMaxTessellation) + "], got " +
                                            std::to_string(tessellation));
    }
}

}  // namespace

std::size_t teapotTriangles(int tessellation) {
    checkTessellation(tessellation);
    const auto t = static_cast<std::size_t>(tessellation);
    return kNets.size() * 2 * t * t;
}

std::vector<BezierPatch> teapotPatches() {
    std::vector<BezierPatch> out(kNets.size());
    for (std::size_t k = 0; k < kNets.size(); ++k)
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) {
                const Vec3d& q = kNets[k][a][b];
                out[k][std::size_t(4 * a + b)] = glm::dvec3(q.x, q.y, q.z);
            }
    return out;
}

// Layout: patch after patch (in the data's order), each (t+1)^2 vertices of its own (no welding
// across patches), row by row of constant v: vertex (i, j) at u = i/t, v = j/t, its texcoord
// (u, v) as orientedNet() defines them. Each grid cell
// gives the triangles (i,j) (i+1,j) (i+1,j+1) and (i,j) (i+1,j+1) (i,j+1). On a collapsed edge the
// second (or first) of these has two coincident corners: 8 t degenerate triangles in all, kept so
// that the count is 64 t^2.
Mesh makeTeapot(int tessellation) {
    const std::size_t triangleCount = teapotTriangles(tessellation);  // validates tessellation
    const int t = tessellation;
    const auto side = static_cast<std::uint32_t>(t + 1);
    const std::size_t vertexCount = kNets.size() * side * side;

    Mesh mesh;
    mesh.positions.reserve(vertexCount);
    mesh.normals.reserve(vertexCount);
    mesh.texcoords.reserve(vertexCount);
    mesh.triangles.reserve(triangleCount);

    for (const Net& net : kNets) {
        const Collapsed collapsed = collapsedEdges(net);
        const auto base = static_cast<std::uint32_t>(mesh.positions.size());
        for (int j = 0; j <= t; ++j) {
            const double v = static_cast<double>(j) / t;
            for (int i = 0; i <= t; ++i) {
                const double u = static_cast<double>(i) / t;
                const Sample s = evaluate(net, u, v);
                const Vec3d n = normalDirection(s, collapsed, i == 0, i == t, j == 0, j == t);
                const double length = std::sqrt(dot(n, n));
                mesh.positions.emplace_back(s.p.x, s.p.y, s.p.z);
                mesh.normals.emplace_back(n.x / length, n.y / length, n.z / length);
                mesh.texcoords.emplace_back(u, v);
            }
        }
        for (std::uint32_t j = 0; j < side - 1; ++j) {
            for (std::uint32_t i = 0; i < side - 1; ++i) {
                const std::uint32_t v00 = base + j * side + i;
                const std::uint32_t v10 = v00 + 1;
                const std::uint32_t v01 = v00 + side;
                const std::uint32_t v11 = v01 + 1;
                mesh.triangles.emplace_back(v00, v10, v11);
                mesh.triangles.emplace_back(v00, v11, v01);
            }
        }
    }
    return mesh;
}

}  // namespace shadediff
