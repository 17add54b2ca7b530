// The exact teapot's packet test (ExactShape::mayHit, all lanes at once)
// against the per-ray test intersect() begins with: the same answer on every
// ray, so the packet path changes no pixel (bit-identical hits).
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "raytrace/exact_surface.h"
#include "src/load/scene_loader.h"

namespace shadediff {
namespace {

bool sameHit(const raytrace::ExactHit& a, const raytrace::ExactHit& b) {
    return std::memcmp(&a.t, &b.t, sizeof a.t) == 0 &&
           std::memcmp(&a.position, &b.position, sizeof a.position) == 0 &&
           std::memcmp(&a.normal, &b.normal, sizeof a.normal) == 0 &&
           std::memcmp(&a.uv, &b.uv, sizeof a.uv) == 0 && a.primitive == b.primitive &&
           a.converged == b.converged;
}

TEST(ExactPacket, MayHitAgreesWithThePerRayTestOnEveryLane) {
    // A rotated, squashed teapot (the pieces' boxes oblique to every axis).
    const Scene scene = loadSceneFromText("teapot.json", R"({
      "image": {"width": 8, "height": 8}, "camera": {"position": [0, 2, 8], "target": [0, 1, 0]},
      "lights": [{"type": "point", "position": [3, 5, 4]}],
      "materials": {"m": {"kd": [0.8, 0.8, 0.8]}},
      "objects": [{"type": "teapot", "material": "m",
                   "transform": {"rotate_deg": [10, 35, 0], "scale": [1, 0.8, 1.2]}}]})");
    ASSERT_TRUE(scene.objects[0].exact);
    const raytrace::ExactShape shape(*scene.objects[0].exact);
    std::mt19937 rng(38);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::size_t kept = 0, hits = 0, tested = 0;
    for (std::size_t piece = 0; piece < shape.primitiveCount(); piece += 7) {
        // Rays from around the teapot through points near the piece's box,
        // a few of them along an axis (pd == 0 on the axis-aligned rows).
        const raytrace::BoundsD b = shape.bounds(piece);
        const glm::dvec3 centre = 0.5 * (b.lower + b.upper), half = 0.5 * (b.upper - b.lower);
        raytrace::RayLanes lanes;
        lanes.count = 1 + int(piece % raytrace::RayLanes::kLanes);
        raytrace::RayD rays[raytrace::RayLanes::kLanes];
        for (int k = 0; k < lanes.count; ++k) {
            const glm::dvec3 target =
                centre + 1.5 * half * glm::dvec3(unit(rng), unit(rng), unit(rng));
            glm::dvec3 origin(6.0 * unit(rng), 6.0 * unit(rng), 6.0 * unit(rng));
            if (k % 5 == 4) origin = glm::dvec3(target.x, target.y, target.z + 7.0);
            rays[k] = {origin, target - origin};
            lanes.ox[k] = origin.x, lanes.oy[k] = origin.y, lanes.oz[k] = origin.z;
            lanes.dx[k] = rays[k].direction.x, lanes.dy[k] = rays[k].direction.y;
            lanes.dz[k] = rays[k].direction.z;
            lanes.tMin[k] = k % 3 == 0 ? 0.0 : 0.3;
            lanes.tMax[k] = k % 4 == 0 ? 0.9 : 1e30;
        }
        for (int k = lanes.count; k % 4 != 0; ++k)
            lanes.ox[k] = lanes.oy[k] = lanes.oz[k] = lanes.dx[k] = lanes.dy[k] = lanes.dz[k] =
                lanes.tMin[k] = lanes.tMax[k] = 0.0;
        bool may[raytrace::RayLanes::kLanes];
        shape.mayHit(piece, lanes, may);
        for (int k = 0; k < lanes.count; ++k, ++tested) {
            raytrace::ExactHit whole, culled;
            const bool hit =
                shape.intersect(piece, rays[k], lanes.tMin[k], lanes.tMax[k], whole, false);
            if (!may[k]) {
                EXPECT_FALSE(hit) << "piece " << piece << " lane " << k;
                continue;
            }
            ++kept;
            hits += hit;
            EXPECT_EQ(shape.intersect(piece, rays[k], lanes.tMin[k], lanes.tMax[k], culled, true),
                      hit);
            if (hit) {
                EXPECT_TRUE(sameHit(whole, culled)) << "piece " << piece << " lane " << k;
            }
        }
    }
    // Both answers occur, and some kept rays hit.
    EXPECT_GT(kept, tested / 20);
    EXPECT_LT(kept, tested);
    EXPECT_GT(hits, 10u);
}

}  // namespace
}  // namespace shadediff
