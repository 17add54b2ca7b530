#include "raytrace/exact_geometry.h"

#include <cmath>
#include <limits>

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

// The ray in world space (its direction is the same in both).
RayD rayOf(RTCRayN* rays, unsigned n, unsigned i, double scale) {
    return {glm::dvec3(RTCRayN_org_x(rays, n, i), RTCRayN_org_y(rays, n, i),
                       RTCRayN_org_z(rays, n, i)) /
                scale,
            {RTCRayN_dir_x(rays, n, i), RTCRayN_dir_y(rays, n, i), RTCRayN_dir_z(rays, n, i)}};
}

// The packet's valid rays, by lane, in world space as intersect() is given
// them (rayOf; tnear and tfar over the scale in float), gathered for
// ExactShape::mayHit (up to RayLanes::kLanes of them from `first` on);
// returns the lane after the last taken.
unsigned gather(const RTCIntersectFunctionNArguments* args, RTCRayN* rays, float scale,
                unsigned first, RayLanes& lanes, unsigned* lane) {
    const unsigned n = args->N;
    lanes.count = 0;
    unsigned i = first;
    for (; i < n && lanes.count < RayLanes::kLanes; ++i) {
        if (args->valid[i] != -1) continue;
        const int k = lanes.count++;
        lane[k] = i;
        const RayD ray = rayOf(rays, n, i, scale);
        lanes.ox[k] = ray.origin.x, lanes.oy[k] = ray.origin.y, lanes.oz[k] = ray.origin.z;
        lanes.dx[k] = ray.direction.x, lanes.dy[k] = ray.direction.y;
        lanes.dz[k] = ray.direction.z;
        lanes.tMin[k] = RTCRayN_tnear(rays, n, i) / scale;
        lanes.tMax[k] = RTCRayN_tfar(rays, n, i) / scale;
    }
    for (int k = lanes.count; k % 4 != 0; ++k)
        lanes.ox[k] = lanes.oy[k] = lanes.oz[k] = lanes.dx[k] = lanes.dy[k] = lanes.dz[k] =
            lanes.tMin[k] = lanes.tMax[k] = 0.0;
    return i;
}

// Embree's contract: for each valid ray, a hit in (tnear, tfar) updates
// tfar and the whole hit (u, v, Ng, ids, instID from the context); a miss
// leaves both untouched.
void intersect(const RTCIntersectFunctionNArguments* args) {
    const auto& geometry = *static_cast<const ExactGeometry*>(args->geometryUserPtr);
    const float scale = geometry.scale;
    auto* context = reinterpret_cast<ExactContext*>(args->context);
    const unsigned n = args->N;
    RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
    RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, n);
    // The rays that may hit the primitive, found on all lanes at once (a
    // ray's tfar changes only by its own hit, so each lane's test sees what
    // a test made just before its intersection would), then each searched.
    RayLanes lanes;
    unsigned lane[RayLanes::kLanes];
    bool may[RayLanes::kLanes];
    for (unsigned next = 0; next < n;) {
        next = gather(args, rays, scale, next, lanes, lane);
        geometry.shape->mayHit(args->primID, lanes, may);
        for (int k = 0; k < lanes.count; ++k) {
            if (!may[k]) continue;
            const unsigned i = lane[k];
            float& tfar = RTCRayN_tfar(rays, n, i);
            ExactHit hit;
            if (!geometry.shape->intersect(args->primID, rayOf(rays, n, i, scale),
                                           RTCRayN_tnear(rays, n, i) / scale, tfar / scale, hit,
                                           true))
                continue;
            // <= the old tfar: rounding is monotone, and scaling by a power of two exact
            tfar = float(hit.t) * scale;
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
    const float scale = geometry.scale;
    const unsigned n = args->N;
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] != -1) continue;
        float& tfar = RTCRayN_tfar(args->ray, n, i);
        ExactHit hit;
        if (geometry.shape->intersect(args->primID, rayOf(args->ray, n, i, scale),
                                      RTCRayN_tnear(args->ray, n, i) / scale, tfar / scale, hit))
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
