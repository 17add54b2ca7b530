// The exact surfaces of `exact` shading (src/scene/scene.h, ExactSurface), ready to
// be ray cast in double precision: the sphere and the cylinder by their
// quadrics, the torus by its quartic (roots isolated, then polished on the
// surface's distance function), the teapot by Newton iteration on its bicubic
// patches. Each shape is a list of primitives with conservative world-space
// bounds, for Embree's user geometry (exact_geometry.h). No Embree here.
//
// The quadrics and the torus are intersected in object space (the world ray
// through objectFromWorld; t is the same parameter in both spaces), their
// normals taken back with the inverse transpose; the teapot's patches are
// mapped to world space once (an affine image of a Bezier patch is the Bezier
// patch of the mapped control points). So rotations and non-uniform scales
// (an ellipsoid, an elliptic cylinder, a squashed torus or teapot) are exact.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "src/scene/scene.h"

namespace shadediff::raytrace {

// A world-space ray in double: origin + t direction (direction need not be unit).
struct RayD {
    glm::dvec3 origin{0.0};
    glm::dvec3 direction{0.0, 0.0, -1.0};
};

// Up to kLanes rays as a structure of arrays (the lanes of a ray packet that
// reach one primitive), for ExactShape::mayHit.
struct RayLanes {
    static constexpr int kLanes = 16;
    double ox[kLanes], oy[kLanes], oz[kLanes];  // origins
    double dx[kLanes], dy[kLanes], dz[kLanes];  // directions
    double tMin[kLanes], tMax[kLanes];
    int count = 0;  // lanes in use, from 0; the lanes after them up to a multiple
                    // of 4 hold zeros (mayHit reads four at a time)
};

// A hit on an exact surface, everything in double.
struct ExactHit {
    double t = 0.0;               // along the ray, in units of its direction
    glm::dvec3 position;          // world space: origin + t direction
    glm::dvec3 normal;            // world space, unit: the surface's outward side (no facing flip)
    glm::dvec2 uv;                // texture coordinates, the tessellated primitive's convention
    std::uint32_t primitive = 0;  // the primitive id AOV (raytracer.h, "Primitive ids")
    bool converged = true;        // false: the teapot's Newton iteration did not converge (a
                                  // grazing ray); the hit is its iterate nearest the ray, within
                                  // 1e-7 of the piece's size (a fallback)
};

// World-space axis-aligned bounds in double.
struct BoundsD {
    glm::dvec3 lower{0.0}, upper{0.0};
};

class ExactShape {
public:
    // `surface` must be Sphere, Cylinder, Torus or Teapot (Faces are meshes).
    explicit ExactShape(const ExactSurface& surface);

    // Primitives handed to Embree: sphere 1, torus 1, cylinder 3 (side, cap
    // y = +h/2, cap y = -h/2; 1 without caps), teapot one per piece (below).
    std::size_t primitiveCount() const;
    // Conservative world-space bounds of primitive `primitive`.
    BoundsD bounds(std::size_t primitive) const;
    // The nearest hit of `primitive` with t in (tMin, tMax), into `hit`.
    bool intersect(std::size_t primitive, const RayD& ray, double tMin, double tMax,
                   ExactHit& hit) const;
    // Whether each ray of `rays` may hit `primitive` (out[i] for lane i):
    // teapot pieces: the ray crosses the piece's oriented box, the test that
    // a piece's search begins with; other kinds: true. Where it says false,
    // intersect() would return false.
    void mayHit(std::size_t primitive, const RayLanes& rays, bool* out) const;
    // The nearest hit of `primitive` on each lane i of `rays` where may[i]
    // (mayHit's answer), into found[i] and hits[i]; a lane's hit is, to the
    // bit, what intersect() gives its ray alone. The teapot's pieces are
    // searched several lanes at once.
    void intersect(std::size_t primitive, const RayLanes& rays, const bool* may, ExactHit* hits,
                   bool* found) const;

    // The teapot's patches are cut into pieces (exactly: the pieces' control
    // nets are the patch's blossoms) until each spans at most kPieceSize of
    // its patch in u and v and its normals lie within kPieceCone degrees of
    // their mean (sampled on a 3 x 3 grid, plus a margin of kConeMargin), at
    // most kPieceDepth halvings deep. A ray more than the cone's angle off
    // a piece's tangent plane crosses it at most once (between two crossings
    // the surface would have a normal at right angles to the ray), so one
    // Newton search from the piece's chord finds that crossing; for a ray
    // closer to grazing Newton also starts in each quarter of the piece, and
    // the nearest root wins.
    static constexpr double kPieceSize = 1.0 / 16.0;
    static constexpr double kPieceCone = 10.0;
    static constexpr double kConeMargin = 3.0;
    static constexpr int kPieceDepth = 7;

private:
    // A piece of a teapot patch, everything in world space (the patches
    // through the object's affine transform are Bezier patches again).
    struct Piece {
        // Its control net relative to `base`, in the power basis: [4 i + j]
        // weighs s^i t^j, (s, t) in [0, 1]^2 the piece's own parameters.
        BezierPatch power;
        // dP/ds's coefficients that are products of them: [j] = 3 power[12 + j],
        // [4 + j] = 2 power[8 + j] (made once; the same products, to the bit).
        glm::dvec3 ds[8];
        glm::dvec3 base{0.0};  // P(0, 0)
        // P(1, 0), P(0, 1), P(1, 1) relative to base: the chord seed's corners.
        glm::dvec3 c10{0.0}, c01{0.0}, c11{0.0};
        // An oriented box around the control points: rows of `axes` are its
        // unit axes (the mean normal first), lower/upper the control
        // points' extent along each.
        glm::dmat3 axes{1.0};
        glm::dvec3 lower{0.0}, upper{0.0};
        double extent = 0.0;     // the box's diagonal
        BoundsD points;          // the control points' axis-aligned box
        double sinCone = 1.0;    // sine of the normals' largest angle from axes' first row
        glm::dvec2 origin{0.0};  // its (u, v) domain in the patch: origin + size [0,1]^2
        double size = 1.0;
        std::uint32_t patch = 0;  // index into the patches
        bool pole = false;        // touches an edge of its patch collapsed to a point
    };
    // Which edges of each patch collapse to a point (the poles).
    struct Collapsed {
        bool u0 = false, u1 = false, v0 = false, v1 = false;
    };

    bool hitSphere(const RayD& ray, double tMin, double tMax, ExactHit& hit) const;
    bool hitCylinder(std::size_t primitive, const RayD& ray, double tMin, double tMax,
                     ExactHit& hit) const;
    bool hitTorus(const RayD& ray, double tMin, double tMax, ExactHit& hit) const;
    // The rays lane[0 .. count) of `rays` (count <= 4), known to cross the
    // piece's box (mayHit), searched at once: found[lane[k]], hits[lane[k]].
    void hitPiece(const Piece& piece, const RayLanes& rays, const int* lane, int count,
                  ExactHit* hits, bool* found) const;
    // The hit's position from the world ray; its normal from object space
    // through the inverse transpose (finish), or already in world space.
    void finish(const RayD& ray, double t, const glm::dvec3& objectNormal, ExactHit& hit) const;
    void finishWorld(const RayD& ray, double t, const glm::dvec3& normal, ExactHit& hit) const;
    glm::dvec3 patchNormal(std::uint32_t patch, double u, double v) const;
    // A piece's domain and its box's axes, before the piece is made.
    struct Leaf {
        std::uint32_t patch;
        glm::dvec2 origin;
        double size;
        glm::dmat3 axes;
        double sinCone;
    };
    // The leaves of patch `patch` over [origin, origin + size]^2.
    void addLeaves(std::uint32_t patch, glm::dvec2 origin, double size, int depth,
                   std::vector<Leaf>& leaves) const;
    // The piece of patch `patch` over that domain, its box along `axes`.
    Piece makePiece(std::uint32_t patch, glm::dvec2 origin, double size, const glm::dmat3& axes,
                    double sinCone) const;

    ExactSurface surface_;
    glm::dmat3 normalFromObject_;  // inverse transpose of worldFromObject's linear part
    std::vector<Piece> pieces_;
    std::vector<BezierPatch> worldPatches_;  // teapot: the patches in world space
    std::vector<Collapsed> collapsed_;
    double orientation_ = 1.0;  // teapot: -1 where the transform mirrors
};

}  // namespace shadediff::raytrace
