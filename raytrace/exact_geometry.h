// Exact surfaces (exact_surface.h) as Embree user geometry: Embree's BVH
// culls by each primitive's bounds and calls back for the rest; the callback
// intersects in double and hands Embree a float t to keep the nearest hit.
// The double-precision hit itself travels back in an extended intersection
// context, one record per ray of the query (by RTCRay::id), so nothing is
// recomputed or lost to float.
#pragma once

#include <embree3/rtcore.h>

#include "raytrace/exact_surface.h"

namespace shadediff::raytrace {

struct ExactRecord {
    unsigned geomID = RTC_INVALID_GEOMETRY_ID;  // whose hit `hit` is; invalid: none yet
    ExactHit hit;
};

// Pass `&context.embree` to rtcIntersect*: Embree hands that pointer back to
// the callbacks, which cast it back (it is the first member). Rays must carry
// ids below kRays. A record is the last exact hit the query accepted for its
// ray; it is the ray's final hit exactly when its geomID is the final geomID
// (every accepted hit is nearer than all before it).
struct ExactContext {
    static constexpr unsigned kRays = 16;
    RTCIntersectContext embree;
    ExactRecord records[kRays];
    ExactContext() { rtcInitIntersectContext(&embree); }
};

// An exact surface as Embree sees it: in Embree's space, world space times
// `scale` (a power of two, so that the change is exact: see
// raytracer.cpp's embreeScale). The callbacks hand `shape` world-space rays
// and Embree its t in Embree's space; ExactRecord::hit stays world space.
struct ExactGeometry {
    const ExactShape* shape = nullptr;
    float scale = 1.0f;
};

// A user geometry over `geometry` (which, and whose shape, must outlive
// it), not yet committed. Null with the device's error set when Embree
// cannot create it.
RTCGeometry newExactGeometry(RTCDevice device, const ExactGeometry& geometry);

}  // namespace shadediff::raytrace
