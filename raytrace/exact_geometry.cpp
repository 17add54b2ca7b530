#include "raytrace/exact_geometry.h"

#include <cmath>
#include <limits>

namespace shadediff::raytrace {
namespace {

// Bounds as Embree's floats, rounded outwards so they still contain the surface.
void bounds(const RTCBoundsFunctionArguments* args) {
    const auto& shape = *static_cast<const ExactShape*>(args->geometryUserPtr);
    const BoundsD b = shape.bounds(args->primID);
    constexpr float kInf = std::numeric_limits<float>::infinity();
    auto down = [](double x) { return std::nextafter(float(x), -kInf); };
    auto up = [](double x) { return std::nextafter(float(x), kInf); };
    RTCBounds& o = *args->bounds_o;
    o.lower_x = down(b.lower.x), o.lower_y = down(b.lower.y), o.lower_z = down(b.lower.z);
    o.upper_x = up(b.upper.x), o.upper_y = up(b.upper.y), o.upper_z = up(b.upper.z);
}

RayD rayOf(RTCRayN* rays, unsigned n, unsigned i) {
    return {{RTCRayN_org_x(rays, n, i), RTCRayN_org_y(rays, n, i), RTCRayN_org_z(rays, n, i)},
            {RTCRayN_dir_x(rays, n, i), RTCRayN_dir_y(rays, n, i), RTCRayN_dir_z(rays, n, i)}};
}

// Embree's contract: for each valid ray, a hit in (tnear, tfar) updates
// tfar and the whole hit (u, v, Ng, ids, instID from the context); a miss
// leaves both untouched.
void intersect(const RTCIntersectFunctionNArguments* args) {
    const auto& shape = *static_cast<const ExactShape*>(args->geometryUserPtr);
    auto* context = reinterpret_cast<ExactContext*>(args->context);
    const unsigned n = args->N;
    RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
    RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, n);
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] != -1) continue;
        float& tfar = RTCRayN_tfar(rays, n, i);
        ExactHit hit;
        if (!shape.intersect(args->primID, rayOf(rays, n, i), RTCRayN_tnear(rays, n, i), tfar, hit))
            continue;
        tfar = float(hit.t);  // <= the old tfar: rounding is monotone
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

// Any hit in (tnear, tfar) occludes: tfar becomes -inf, Embree's mark.
void occluded(const RTCOccludedFunctionNArguments* args) {
    const auto& shape = *static_cast<const ExactShape*>(args->geometryUserPtr);
    const unsigned n = args->N;
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] != -1) continue;
        float& tfar = RTCRayN_tfar(args->ray, n, i);
        ExactHit hit;
        if (shape.intersect(args->primID, rayOf(args->ray, n, i), RTCRayN_tnear(args->ray, n, i),
                            tfar, hit))
            tfar = -std::numeric_limits<float>::infinity();
    }
}

}  // namespace

RTCGeometry newExactGeometry(RTCDevice device, const ExactShape& shape) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    if (!g) return nullptr;
    auto* user = const_cast<ExactShape*>(&shape);  // Embree's pointer is not const; never written
    rtcSetGeometryUserPrimitiveCount(g, unsigned(shape.primitiveCount()));
    rtcSetGeometryUserData(g, user);
    rtcSetGeometryBoundsFunction(g, &bounds, user);
    rtcSetGeometryIntersectFunction(g, &intersect);
    rtcSetGeometryOccludedFunction(g, &occluded);
    return g;
}

}  // namespace shadediff::raytrace
