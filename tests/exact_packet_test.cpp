// The exact teapot's packet search (ExactShape::mayHit, then intersect() on
// several lanes at once) against the search of each ray alone: the same
// answer, to the bit, on every lane, whichever rays share its lanes, so the
// packet path changes no pixel.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <stdexcept>
#include <string>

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

void setLane(raytrace::RayLanes& lanes, int k, const raytrace::RayD& ray, double tMin,
             double tMax) {
    lanes.ox[k] = ray.origin.x, lanes.oy[k] = ray.origin.y, lanes.oz[k] = ray.origin.z;
    lanes.dx[k] = ray.direction.x, lanes.dy[k] = ray.direction.y;
    lanes.dz[k] = ray.direction.z;
    lanes.tMin[k] = tMin, lanes.tMax[k] = tMax;
}

// The exact teapot under `transform` (a scene file's transform object).
raytrace::ExactShape teapot(const std::string& transform) {
    const Scene scene = loadSceneFromText("teapot.json", R"({
      "image": {"width": 8, "height": 8}, "camera": {"position": [0, 2, 8], "target": [0, 1, 0]},
      "lights": [{"type": "point", "position": [3, 5, 4]}],
      "materials": {"m": {"kd": [0.8, 0.8, 0.8]}},
      "objects": [{"type": "teapot", "material": "m", "transform": )" +
                                                             transform + "}]}");
    // (a helper cannot ASSERT; the test fails on the exception instead)
    if (!scene.objects[0].exact) throw std::runtime_error("the teapot has no exact surface");
    return raytrace::ExactShape(*scene.objects[0].exact);
}

TEST(ExactPacket, EveryLaneGetsWhatItsRayAloneGets) {
    // A rotated, squashed and mirrored teapot (the pieces' boxes oblique to
    // every axis, the normals' orientation flipped).
    const raytrace::ExactShape shape =
        teapot(R"({"rotate_deg": [10, 35, 0], "scale": [-1, 0.8, 1.2]})");
    std::mt19937 rng(38);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::size_t searched = 0, hits = 0, grazingHits = 0, tested = 0;
    for (std::size_t piece = 0; piece < shape.primitiveCount(); piece += 5) {
        const raytrace::BoundsD b = shape.bounds(piece);
        const glm::dvec3 centre = 0.5 * (b.lower + b.upper), half = 0.5 * (b.upper - b.lower);
        // A hit near the middle of the piece, whose tangent plane the grazing rays below skim.
        raytrace::ExactHit anchor;
        const glm::dvec3 eye = centre + 5.0 * glm::normalize(glm::dvec3(unit(rng), 1.0, unit(rng)));
        const bool anchored = shape.intersect(piece, {eye, centre - eye}, 0.0, 1e30, anchor);
        raytrace::RayLanes lanes;
        lanes.count = 1 + int(piece % raytrace::RayLanes::kLanes);
        raytrace::RayD rays[raytrace::RayLanes::kLanes];
        for (int k = 0; k < lanes.count; ++k) {
            const glm::dvec3 target =
                centre + 1.5 * half * glm::dvec3(unit(rng), unit(rng), unit(rng));
            glm::dvec3 origin(6.0 * unit(rng), 6.0 * unit(rng), 6.0 * unit(rng));
            if (k % 5 == 4) origin = glm::dvec3(target.x, target.y, target.z + 7.0);
            rays[k] = {origin, target - origin};
            if (anchored && k % 3 == 1) {
                // Within a degree of the tangent plane, through a point just off the surface.
                const glm::dvec3 n = anchor.normal;
                glm::dvec3 along =
                    glm::normalize(glm::cross(n, glm::dvec3(unit(rng), unit(rng), 1.0)));
                along += 0.015 * unit(rng) * n;
                const glm::dvec3 through = anchor.position + 1e-3 * unit(rng) * n;
                rays[k] = {through - 3.0 * along, along};
            }
            // Intervals that cut some hits off: the targets lie at t = 1, the
            // grazing rays' tangent points at t = 3.
            const double middle = anchored && k % 3 == 1 ? 3.0 : 1.0;
            setLane(lanes, k, rays[k], k % 4 == 2 ? middle : 0.0, k % 4 == 0 ? middle : 1e30);
        }
        for (int k = lanes.count; k % 4 != 0; ++k)
            setLane(lanes, k, {glm::dvec3(0.0), glm::dvec3(0.0)}, 0, 0);
        bool may[raytrace::RayLanes::kLanes];
        shape.mayHit(piece, lanes, may);
        // Some lanes the packet search skips: the others must not notice.
        for (int k = 0; k < lanes.count; ++k) may[k] = may[k] && (k + piece) % 7 != 3;
        raytrace::ExactHit packet[raytrace::RayLanes::kLanes];
        bool found[raytrace::RayLanes::kLanes];
        shape.intersect(piece, lanes, may, packet, found);
        for (int k = 0; k < lanes.count; ++k, ++tested) {
            raytrace::ExactHit alone;
            const bool hit = shape.intersect(piece, rays[k], lanes.tMin[k], lanes.tMax[k], alone);
            if (!may[k]) {
                EXPECT_FALSE(found[k]) << "piece " << piece << " lane " << k;
                continue;
            }
            ++searched;
            ASSERT_EQ(found[k], hit) << "piece " << piece << " lane " << k;
            if (!hit) continue;
            ++hits;
            grazingHits += anchored && k % 3 == 1;
            EXPECT_TRUE(sameHit(packet[k], alone)) << "piece " << piece << " lane " << k;
        }
    }
    // Both answers occur, and grazing rays hit too.
    EXPECT_GT(searched, tested / 20);
    EXPECT_LT(searched, tested);
    EXPECT_GT(hits, 10u);
    EXPECT_GT(grazingHits, 10u);
}

// The box test says no only where the search finds nothing: rays from
// every side through the piece's box, searched whatever the box test says.
TEST(ExactPacket, TheBoxTestSkipsOnlyMisses) {
    const raytrace::ExactShape shape =
        teapot(R"({"rotate_deg": [0, 20, 15], "scale": [1, 1.3, 0.9]})");
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::size_t rejected = 0, kept = 0;
    for (std::size_t piece = 0; piece < shape.primitiveCount(); piece += 3) {
        const raytrace::BoundsD b = shape.bounds(piece);
        const glm::dvec3 centre = 0.5 * (b.lower + b.upper), half = 0.5 * (b.upper - b.lower);
        raytrace::RayLanes lanes;
        lanes.count = raytrace::RayLanes::kLanes;
        raytrace::RayD rays[raytrace::RayLanes::kLanes];
        for (int k = 0; k < lanes.count; ++k) {
            const glm::dvec3 target =
                centre + 1.2 * half * glm::dvec3(unit(rng), unit(rng), unit(rng));
            const glm::dvec3 origin = target + 4.0 * glm::dvec3(unit(rng), unit(rng), unit(rng));
            rays[k] = {origin, target - origin};
            setLane(lanes, k, rays[k], 0.0, 1e30);
        }
        bool may[raytrace::RayLanes::kLanes], all[raytrace::RayLanes::kLanes];
        shape.mayHit(piece, lanes, may);
        for (bool& a : all) a = true;
        raytrace::ExactHit hits[raytrace::RayLanes::kLanes];
        bool found[raytrace::RayLanes::kLanes];
        shape.intersect(piece, lanes, all, hits, found);
        for (int k = 0; k < lanes.count; ++k) {
            if (may[k]) {
                ++kept;
                continue;
            }
            ++rejected;
            EXPECT_FALSE(found[k]) << "piece " << piece << " lane " << k;
        }
    }
    EXPECT_GT(rejected, 100u);
    EXPECT_GT(kept, 100u);
}

}  // namespace
}  // namespace shadediff
