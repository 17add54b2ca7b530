#include "raytrace/exact_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "raytrace/codegen.h"

namespace shadediff::raytrace {
namespace {

// Bounds as Embree's floats, rounded outwards so they still contain the surface.
void bounds(const RTCBoundsFunctionArguments* args) {
    const auto& geometry = *static_cast<const ExactGeometry*>(args->geometryUserPtr);
    BoundsD b = geometry.shape->bounds(args->primID);
    b.lower *= double(geometry.scale);
    b.upper *= double(geometry.scale);
    constexpr float kInf = std::numeric_limits<float>::infinity();
    auto down = [](double x) { return std::nextafter(float(x), -kInf); };
    auto up = [](double x) { return std::nextafter(float(x), kInf); };
    RTCBounds& o = *args->bounds_o;
    o.lower_x = down(b.lower.x), o.lower_y = down(b.lower.y), o.lower_z = down(b.lower.z);
    o.upper_x = up(b.upper.x), o.upper_y = up(b.upper.y), o.upper_z = up(b.upper.z);
}

// Embree's space to world space: times 1 / scale, which is exact (a power
// of two), so the same to the bit as dividing by the scale.
struct Unscale {
    double d;
    float f;
};
Unscale unscaleOf(float scale) { return {1.0 / double(scale), 1.0f / scale}; }

// The ray in world space (its direction is the same in both).
RayD rayOf(RTCRayN* rays, unsigned n, unsigned i, Unscale unscale) {
    return {glm::dvec3(RTCRayN_org_x(rays, n, i), RTCRayN_org_y(rays, n, i),
                       RTCRayN_org_z(rays, n, i)) *
                unscale.d,
            {RTCRayN_dir_x(rays, n, i), RTCRayN_dir_y(rays, n, i), RTCRayN_dir_z(rays, n, i)}};
}

// The packet's lanes first .. first + count (count = min(n - first,
// RayLanes::kLanes)), lane k of `lanes` holding lane first + k, in world
// space as rayOf gives them (tnear and tfar unscaled in float), for
// ExactShape::mayHit; valid[k] whether the packet's lane is valid (the
// others hold zeros).
void gather(const RTCIntersectFunctionNArguments* args, RTCRayN* rays, Unscale unscale,
            unsigned first, RayLanes& lanes, bool* valid) {
    const unsigned n = args->N;
    lanes.count = int(std::min(n - first, unsigned(RayLanes::kLanes)));
    // Each field's lanes lie side by side in the packet (RTCRayN is a
    // structure of arrays): read on every lane, kept on the valid ones.
    const int* on = args->valid + first;
    const float *ox = &RTCRayN_org_x(rays, n, first), *oy = &RTCRayN_org_y(rays, n, first),
                *oz = &RTCRayN_org_z(rays, n, first);
    const float *dx = &RTCRayN_dir_x(rays, n, first), *dy = &RTCRayN_dir_y(rays, n, first),
                *dz = &RTCRayN_dir_z(rays, n, first);
    const float *tnear = &RTCRayN_tnear(rays, n, first), *tfar = &RTCRayN_tfar(rays, n, first);
    for (int k = 0; k < lanes.count; ++k) {
        const bool v = on[k] == -1;
        valid[k] = v;
        lanes.ox[k] = v ? double(ox[k]) * unscale.d : 0.0;
        lanes.oy[k] = v ? double(oy[k]) * unscale.d : 0.0;
        lanes.oz[k] = v ? double(oz[k]) * unscale.d : 0.0;
        lanes.dx[k] = v ? double(dx[k]) : 0.0;
        lanes.dy[k] = v ? double(dy[k]) : 0.0;
        lanes.dz[k] = v ? double(dz[k]) : 0.0;
        lanes.tMin[k] = v ? double(tnear[k] * unscale.f) : 0.0;
        lanes.tMax[k] = v ? double(tfar[k] * unscale.f) : 0.0;
    }
    for (int k = lanes.count; k % 4 != 0; ++k)
        lanes.ox[k] = lanes.oy[k] = lanes.oz[k] = lanes.dx[k] = lanes.dy[k] = lanes.dz[k] =
            lanes.tMin[k] = lanes.tMax[k] = 0.0;
}

// Embree's contract: for each valid ray, a hit in (tnear, tfar) updates
// tfar and the whole hit (u, v, Ng, ids, instID from the context); a miss
// leaves both untouched. Compiled in the clones and flattened, so that the
// gathering vectorises there.
SHADEDIFF_FLATTEN SHADEDIFF_CLONES void intersect(const RTCIntersectFunctionNArguments* args) {
    const auto& geometry = *static_cast<const ExactGeometry*>(args->geometryUserPtr);
    const float scale = geometry.scale;
    auto* context = reinterpret_cast<ExactContext*>(args->context);
    const unsigned n = args->N;
    RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
    RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, n);
    // The rays that may hit the primitive, found on all lanes at once, then
    // searched several at once (a ray's tfar changes only by its own hit, so
    // each lane sees what a test of its ray alone would).
    const Unscale unscale = unscaleOf(scale);
    RayLanes lanes;
    bool valid[RayLanes::kLanes], may[RayLanes::kLanes], found[RayLanes::kLanes];
    ExactHit searched[RayLanes::kLanes];
    for (unsigned first = 0; first < n; first += RayLanes::kLanes) {
        gather(args, rays, unscale, first, lanes, valid);
        geometry.shape->mayHit(args->primID, lanes, may);
        for (int k = 0; k < lanes.count; ++k) may[k] = may[k] && valid[k];
        geometry.shape->intersect(args->primID, lanes, may, searched, found);
        for (int k = 0; k < lanes.count; ++k) {
            if (!found[k]) continue;
            const unsigned i = first + unsigned(k);
            const ExactHit& hit = searched[k];
            // <= the old tfar: rounding is monotone, and scaling by a power of two exact
            RTCRayN_tfar(rays, n, i) = float(hit.t) * scale;
            RTCHitN_Ng_x(hits, n, i) = float(hit.normal.x);
            RTCHitN_Ng_y(hits, n, i) = float(hit.normal.y);
            RTCHitN_Ng_z(hits, n, i) = float(hit.normal.z);
            RTCHitN_u(hits, n, i) = float(hit.uv.x);
            RTCHitN_v(hits, n, i) = float(hit.uv.y);
            RTCHitN_primID(hits, n, i) = args->primID;
            RTCHitN_geomID(hits, n, i) = args->geomID;
            RTCHitN_instID(hits, n, i, 0) = args->context->instID[0];
            const unsigned id = RTCRayN_id(rays, n, i);
            if (id < ExactContext::kRays) context->records[id] = {args->geomID, hit};
        }
    }
}

// Any hit in (tnear, tfar) occludes: tfar becomes -inf, Embree's mark.
void occluded(const RTCOccludedFunctionNArguments* args) {
    const auto& geometry = *static_cast<const ExactGeometry*>(args->geometryUserPtr);
    const Unscale unscale = unscaleOf(geometry.scale);
    const unsigned n = args->N;
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] != -1) continue;
        float& tfar = RTCRayN_tfar(args->ray, n, i);
        ExactHit hit;
        if (geometry.shape->intersect(args->primID, rayOf(args->ray, n, i, unscale),
                                      RTCRayN_tnear(args->ray, n, i) * unscale.f, tfar * unscale.f,
                                      hit))
            tfar = -std::numeric_limits<float>::infinity();
    }
}

}  // namespace

RTCGeometry newExactGeometry(RTCDevice device, const ExactGeometry& geometry) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    if (!g) return nullptr;
    // Embree's pointer is not const; never written
    auto* user = const_cast<ExactGeometry*>(&geometry);
    rtcSetGeometryUserPrimitiveCount(g, unsigned(geometry.shape->primitiveCount()));
    rtcSetGeometryUserData(g, user);
    rtcSetGeometryBoundsFunction(g, &bounds, user);
    rtcSetGeometryIntersectFunction(g, &intersect);
    rtcSetGeometryOccludedFunction(g, &occluded);
    return g;
}

}  // namespace shadediff::raytrace
