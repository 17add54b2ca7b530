// Procedural primitives, built in object space with exact normals. Each
// returns an indexed mesh whose triangle count follows the formula given with
// it; Mesh::materials is left empty (the scene loader assigns one per object).
// Texture coordinates are provided for every primitive: u around, v up.
#pragma once

#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "src/scene/scene.h"

namespace shadediff {

// Square grid in the XZ plane centred on the origin, normal +Y, size (x, z)
// in world units, `subdivisions` >= 1 cells per side: 2 * s^2 triangles.
Mesh makePlane(glm::vec2 size, int subdivisions);
std::size_t planeTriangles(int subdivisions);

// Axis-aligned box centred on the origin, edge lengths `size`, each face its
// own 4 vertices (sharp edges): 12 triangles.
Mesh makeCube(glm::vec3 size);
inline constexpr std::size_t kCubeTriangles = 12;

// UV sphere centred on the origin: `segments` >= 3 around Y, `rings` >= 2
// from pole to pole. Triangle fans at the poles: 2 * segments * (rings - 1).
Mesh makeSphere(float radius, int segments, int rings);
std::size_t sphereTriangles(int segments, int rings);

// Cylinder along Y centred on the origin, radius and height in world units,
// `segments` >= 3 around. Side 2 * segments, each cap (with its own flat
// normals) segments: 4 * segments with caps, 2 * segments without.
Mesh makeCylinder(float radius, float height, int segments, bool caps);
std::size_t cylinderTriangles(int segments, bool caps);

// Torus around Y centred on the origin: `segments` >= 3 around the main ring
// (radius majorRadius), `rings` >= 3 around the tube (radius minorRadius):
// 2 * segments * rings triangles.
Mesh makeTorus(float majorRadius, float minorRadius, int segments, int rings);
std::size_t torusTriangles(int segments, int rings);

// Newell's teapot from its 32 bicubic Bezier patches (teapot.cpp), Y up, the
// classic size: bounds (-3, 0, -2) .. (3.434, 3.15, 2), spout towards +X.
// Each patch is a `tessellation` x `tessellation` grid of quads, so
// 2 * 32 * t^2 = 64 t^2 triangles, t >= 1.
Mesh makeTeapot(int tessellation);
std::size_t teapotTriangles(int tessellation);

// The 32 patches makeTeapot tessellates, in its order, object space, each
// parameterised as makeTeapot's texture coordinates: dP/du x dP/dv points out
// of the teapot. On a collapsed edge (the lid's top and the bottom's centre,
// where a whole edge of control points is one point) the normal is the limit
// of dP/du x dP/dv from inside the patch.
std::vector<BezierPatch> teapotPatches();

// Applies worldFromObject to positions and the inverse transpose to normals
// (renormalised). A transform that mirrors (negative determinant) also flips
// the triangles' winding so that counter-clockwise stays the front.
void transformMesh(Mesh& mesh, const glm::mat4& worldFromObject);

}  // namespace shadediff
