// The view and the lights shadediff builds for a model it knows nothing else
// about (docs/scene-format.md, "Framing and the light rig"): a camera framed
// to the model's bounding sphere from a three-quarter view, and a key, fill
// and rim light scaled to it. Used for bare model files and for a scene's
// `"camera": {"frame": ...}` and `"lights": "rig"`.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "src/scene/scene.h"

namespace shadediff {

// The free border around the framed bounding sphere: its image fits inside
// the central (1 - kFrameMargin) of the half-height (of the half-width, when
// the image is taller than wide). 0.1: every covered pixel lies within 90% of
// the way from the image centre to the nearest edge.
inline constexpr float kFrameMargin = 0.1f;
// The three-quarter view: the eye sits kFrameAzimuthDeg around the up axis
// from the front (towards the right) and kFrameElevationDeg above the
// horizon, looking at the sphere's centre. "Front" is +Z for a +Y up, -Y for
// +Z up (Blender's front view), in general +Z (else -Y) made perpendicular to up.
inline constexpr float kFrameAzimuthDeg = 45.0f;
inline constexpr float kFrameElevationDeg = 30.0f;
// near and far sit this factor of the radius in front of and behind the
// sphere: a far/near ratio of about 2.4 at 45 degrees, so depth precision is good.
inline constexpr float kFrameDepthPadding = 1.01f;

// The largest bounding-sphere radius (world units) the framing takes. Both
// renderers compute in float, and a framed view squares distances of a few
// radii (normalize(), the inverse-square attenuation) and lights it with
// intensities of 10 R^2 (lightRig): above this those overflow float (1e20
// gave an eye at infinity and NaN shaders).
inline constexpr double kMaxFramedRadius = 1e18;
// Below this radius a framed model is framed as well as any, but the rig's
// key light sits closer than the shading model's attenuation floor reaches
// (SD_MIN_ATTENUATION_DENOMINATOR, 1e-12 = (1e-6)^2, src/shading/model.glsl):
// it renders darker than the same model at unit scale (a triangle at 1e-8:
// 0.135 where 0.48), so the loader warns.
inline constexpr double kDimFramedRadius = 1e-6;

struct BoundingSphere {
    glm::vec3 center{0.0f};  // world space: the centre of the meshes' axis-aligned bounds
    float radius = 1.0f;     // world units: the largest distance from it to a vertex, > 0
    // The same radius in double, before any raising (0 for one point): what
    // framingProblem judges; radius would be inf where it passes float's range.
    double exactRadius = 1.0;
    // The largest side of the meshes' axis-aligned bounds, world units.
    double extent = 0.0;
};

// The sphere around every vertex of `meshes` (world space), computed in
// double. No vertex at all: the unit sphere at the origin. The radius is
// raised to 1e-6 x |center| (about 16 float steps of the centre: the eye and
// the target stay apart) and, for one point at the origin, to 1e-6; a model
// of any size above that is framed to fill the view.
BoundingSphere boundingSphere(const std::vector<const Mesh*>& meshes);

// Why `sphere` cannot be framed, or "" when it can: "model too large to
// frame (extent E world units, ...)" past kMaxFramedRadius, with what to do.
std::string framingProblem(const BoundingSphere& sphere);
// What to warn about a framable `sphere`, or "": a model below
// kDimFramedRadius, which the rig lights more dimly than at unit scale.
std::string framingWarning(const BoundingSphere& sphere);

// The camera framing `sphere`: target its centre, the three-quarter view
// above, at the distance where the sphere's silhouette has the angular
// radius atan((1 - kFrameMargin) tan(fov_y / 2)) (with the horizontal half
// field of view instead where that is smaller: aspect = width / height < 1),
// near and far kFrameDepthPadding radii in front of and behind the sphere.
// `up` (non-zero) and `fovYDeg` (in (0, 180)) are kept.
Camera frameCamera(const BoundingSphere& sphere, glm::vec3 up, float fovYDeg, float aspect);

// The default light rig for `sphere` (centre c, radius R) seen by `camera`,
// every light at 4R from c, directions relative to the view (e: towards the
// eye, r: the camera's right, u: its up):
// - key: a point light 45 degrees to the left of the eye and 35 degrees up,
//   Id = Is = 7 R^2 with the default inverse-square attenuation, so that
//   where it reaches the model (about 3R) Id a is about 0.75. On a sphere
//   with the default material (kd 0.8, ks 0.5, ns 32) its Blinn-Phong
//   highlight, on the visible side, adds 0.35 and the brightest pixel is
//   0.86, below white, at any scale (tests/framing_test.cpp);
// - fill: a directional light from 60 degrees to the right, 10 degrees below
//   the eye's height, Id = 0.25, Is = 0 (no second highlight);
// - rim: a spot light behind the model and 45 degrees up, aimed at c, cutoff
//   20 degrees, full inside 15 (the sphere subtends asin(1/4) = 14.5),
//   Id = Is = 10 R^2.
// Directions are unit vectors that normalising again leaves unchanged, so a
// rig written out as JSON loads back bit for bit.
std::vector<Light> lightRig(const BoundingSphere& sphere, const Camera& camera);

}  // namespace shadediff
