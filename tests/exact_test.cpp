// The `exact` shading mode against an independent evaluation written here:
// each curved primitive's surface intersected in double by this file's own
// code (a quadratic for the sphere and the cylinder, a march plus bisection
// on the torus' distance function, Newton in (u, v, t) on the teapot's
// Bezier patches), shaded with the double-precision model (src/shading,
// f64), at the pixel centres the ray tracer samples. And the twin modes
// converging to the exact image as the tessellation grows, measured as
// shading error (both images one sample at each pixel centre).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "raytrace/raytracer.h"
#include "src/load/scene_loader.h"
#include "src/scene/camera.h"
#include "src/scene/primitives.h"
#include "src/scene/texture.h"
#include "src/shading/model.h"

namespace shadediff {
namespace {

using glm::dvec2;
using glm::dvec3;
using glm::dvec4;

constexpr double kPi = 3.14159265358979323846;

Frame render(const Scene& scene, Shading shading, raytrace::Timings* timings = nullptr) {
    raytrace::Options o;
    o.render = scene.render;
    o.render.shading = shading;
    o.render.spp = 1;  // one sample at each pixel centre
    return raytrace::render(scene, o, timings);
}

// ---- the test's own geometry ---------------------------------------------------

// worldFromObject = T Rz Ry Rx S, written out from the scene's numbers
// (docs/design.md: scale, then rotate about X, Y, Z, then translate).
glm::dmat4 ownWorldFromObject(const Transform& t) {
    const double ax = t.rotateDeg.x * kPi / 180, ay = t.rotateDeg.y * kPi / 180,
                 az = t.rotateDeg.z * kPi / 180;
    const glm::dmat3 rx(1, 0, 0, 0, std::cos(ax), std::sin(ax), 0, -std::sin(ax), std::cos(ax));
    const glm::dmat3 ry(std::cos(ay), 0, -std::sin(ay), 0, 1, 0, std::sin(ay), 0, std::cos(ay));
    const glm::dmat3 rz(std::cos(az), std::sin(az), 0, -std::sin(az), std::cos(az), 0, 0, 0, 1);
    const glm::dmat3 s(t.scale.x, 0, 0, 0, t.scale.y, 0, 0, 0, t.scale.z);
    glm::dmat4 m(rz * ry * rx * s);
    m[3] = dvec4(dvec3(t.translate), 1.0);
    return m;
}

struct OwnHit {
    double t = 0.0;
    dvec3 normal;  // object space, outward, not unit
    dvec2 uv;      // the tessellation's texture coordinates
};

// u = phi / 2 pi with P = (sin phi, ., cos phi): makeSphere's, makeCylinder's, makeTorus's.
double around(double x, double z) {
    const double phi = std::atan2(x, z);
    return (phi < 0 ? phi + 2 * kPi : phi) / (2 * kPi);
}

// The smallest t > tMin of a t^2 + b t + c = 0, by the school formula.
std::optional<double> firstRoot(double a, double b, double c, double tMin,
                                double (*accept)(double, const void*) = nullptr,
                                const void* data = nullptr) {
    const double disc = b * b - 4 * a * c;
    if (disc < 0 || a == 0) return std::nullopt;
    const double r[2] = {(-b - std::sqrt(disc)) / (2 * a), (-b + std::sqrt(disc)) / (2 * a)};
    for (double t : r)
        if (t > tMin && (!accept || accept(t, data) > 0)) return t;
    return std::nullopt;
}

std::optional<OwnHit> sphereHit(const ExactSurface& e, dvec3 o, dvec3 d, double tMin) {
    const dvec3 q = o - e.center;
    const auto t =
        firstRoot(glm::dot(d, d), 2 * glm::dot(q, d), glm::dot(q, q) - e.radius * e.radius, tMin);
    if (!t) return std::nullopt;
    const dvec3 n = (q + *t * d) / e.radius;
    return OwnHit{*t, n, {around(n.x, n.z), 1 - std::acos(std::clamp(n.y, -1.0, 1.0)) / kPi}};
}

std::optional<OwnHit> cylinderHit(const ExactSurface& e, dvec3 o, dvec3 d, double tMin) {
    const double r = e.radius, h = e.height / 2;
    std::optional<OwnHit> best;
    auto keep = [&](OwnHit hit) {
        if (!best || hit.t < best->t) best = hit;
    };
    struct Data {
        dvec3 o, d;
        double h;
    } data{o, d, h};
    const auto side = firstRoot(
        d.x * d.x + d.z * d.z, 2 * (o.x * d.x + o.z * d.z), o.x * o.x + o.z * o.z - r * r, tMin,
        [](double t, const void* p) {
            const Data& k = *static_cast<const Data*>(p);
            return std::abs(k.o.y + t * k.d.y) <= k.h ? 1.0 : -1.0;
        },
        &data);
    if (side) {
        const dvec3 p = o + *side * d;
        keep({*side, {p.x, 0, p.z}, {around(p.x, p.z), (p.y + h) / e.height}});
    }
    for (double y : {h, -h}) {
        if (!e.caps || d.y == 0) continue;
        const double t = (y - o.y) / d.y;
        const dvec3 p = o + t * d;
        if (t > tMin && p.x * p.x + p.z * p.z <= r * r)
            keep({t, {0, y, 0}, {0.5 + 0.5 * p.x / r, 0.5 + 0.5 * p.z / r}});
    }
    return best;
}

// The torus by its distance function g = (sqrt(x^2 + z^2) - R)^2 + y^2 - r^2
// marched along the ray in 4096 steps across its bounding sphere, the first
// sign change bisected to the last bit.
std::optional<OwnHit> torusHit(const ExactSurface& e, dvec3 o, dvec3 d, double tMin) {
    const double R = e.majorRadius, r = e.minorRadius, outer = R + r;
    auto g = [&](double t) {
        const dvec3 p = o + t * d;
        const double q = std::sqrt(p.x * p.x + p.z * p.z) - R;
        return q * q + p.y * p.y - r * r;
    };
    const double a = glm::dot(d, d), b = glm::dot(o, d), c = glm::dot(o, o) - outer * outer;
    const double disc = b * b - a * c;
    if (disc <= 0) return std::nullopt;
    double t0 = std::max(tMin, (-b - std::sqrt(disc)) / a), t1 = (-b + std::sqrt(disc)) / a;
    if (t1 <= t0) return std::nullopt;
    constexpr int kSteps = 4096;
    double prev = t0, gPrev = g(t0);
    for (int i = 1; i <= kSteps; ++i) {
        const double t = t0 + (t1 - t0) * i / kSteps, gt = g(t);
        if (gPrev > 0 && gt <= 0) {
            double lo = prev, hi = t;
            for (int k = 0; k < 200 && hi - lo > 0; ++k) {
                const double mid = 0.5 * (lo + hi);
                if (mid == lo || mid == hi) break;
                (g(mid) > 0 ? lo : hi) = mid;
            }
            const dvec3 p = o + hi * d;
            const double q = std::sqrt(p.x * p.x + p.z * p.z);
            const dvec3 n(p.x * (q - R) / q, p.y, p.z * (q - R) / q);
            const double psi = std::atan2(p.y, q - R);
            return OwnHit{hi, n, {around(p.x, p.z), (psi < 0 ? psi + 2 * kPi : psi) / (2 * kPi)}};
        }
        prev = t, gPrev = gt;
    }
    return std::nullopt;
}

// Newell's patches: Bernstein evaluation with first and mixed derivatives.
struct PatchPoint {
    dvec3 p, pu, pv, puv;
};
PatchPoint evalPatch(const BezierPatch& net, double u, double v) {
    auto basis = [](double t, double* b, double* db) {
        const double s = 1 - t;
        b[0] = s * s * s, b[1] = 3 * t * s * s, b[2] = 3 * t * t * s, b[3] = t * t * t;
        db[0] = -3 * s * s, db[1] = 3 * s * s - 6 * t * s, db[2] = 6 * t * s - 3 * t * t;
        db[3] = 3 * t * t;
    };
    double bu[4], du[4], bv[4], dv[4];
    basis(u, bu, du);
    basis(v, bv, dv);
    PatchPoint r{};
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
            const dvec3& q = net[std::size_t(4 * a + b)];
            r.p += bu[a] * bv[b] * q, r.pu += du[a] * bv[b] * q;
            r.pv += bu[a] * dv[b] * q, r.puv += du[a] * dv[b] * q;
        }
    return r;
}

// The outward normal: dP/du x dP/dv, and within 1e-7 of an edge collapsed
// to a point (where dP/du vanishes like the distance to it) the limit there,
// from the mixed derivative (teapot.cpp's normalDirection).
dvec3 patchNormal(const BezierPatch& net, double u, double v) {
    const PatchPoint s = evalPatch(net, u, v);
    auto collapsed = [&](int first, int step) {
        for (int i = 1; i < 4; ++i)
            if (net[std::size_t(first + i * step)] != net[std::size_t(first)]) return false;
        return true;
    };
    constexpr double kEdge = 1e-7;
    if (v > 1 - kEdge && collapsed(3, 4)) return -glm::cross(s.puv, s.pv);
    if (v < kEdge && collapsed(0, 4)) return glm::cross(s.puv, s.pv);
    if (u > 1 - kEdge && collapsed(12, 1)) return -glm::cross(s.pu, s.puv);
    if (u < kEdge && collapsed(0, 1)) return glm::cross(s.pu, s.puv);
    return glm::cross(s.pu, s.pv);
}

// Whether the ray crosses the box of `net`'s control points for some t > tMin.
bool crossesHull(const BezierPatch& net, dvec3 o, dvec3 d, double tMin, double tMax) {
    dvec3 lo = net[0], hi = net[0];
    for (const dvec3& q : net) lo = glm::min(lo, q), hi = glm::max(hi, q);
    const dvec3 pad(1e-9 * (glm::length(hi - lo) + glm::length(lo)));
    lo -= pad, hi += pad;
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0) {
            if (o[k] < lo[k] || o[k] > hi[k]) return false;
            continue;
        }
        double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
        if (a > b) std::swap(a, b);
        tMin = std::max(tMin, a), tMax = std::min(tMax, b);
    }
    return tMin <= tMax;
}

// The halves of a net in u (a) or v (b) by de Casteljau at 1/2.
void halve(const BezierPatch& net, bool alongU, BezierPatch& first, BezierPatch& second) {
    for (int k = 0; k < 4; ++k) {
        auto at = [&](int i) { return std::size_t(alongU ? 4 * i + k : 4 * k + i); };
        const dvec3 p0 = net[at(0)], p1 = net[at(1)], p2 = net[at(2)], p3 = net[at(3)];
        const dvec3 q0 = (p0 + p1) / 2.0, q1 = (p1 + p2) / 2.0, q2 = (p2 + p3) / 2.0;
        const dvec3 r0 = (q0 + q1) / 2.0, r1 = (q1 + q2) / 2.0, m = (r0 + r1) / 2.0;
        first[at(0)] = p0, first[at(1)] = q0, first[at(2)] = r0, first[at(3)] = m;
        second[at(0)] = m, second[at(1)] = r1, second[at(2)] = q2, second[at(3)] = p3;
    }
}

// Newton on P(u, v) - (o + t d) = 0 in all three unknowns, J = [dP/du, dP/dv, -d],
// from (u, v) on the patch `net`; the root, if it converges inside the patch.
std::optional<dvec3> newtonUvt(const BezierPatch& net, dvec2 seed, dvec3 o, dvec3 d) {
    dvec3 x(seed, glm::dot(evalPatch(net, seed.x, seed.y).p - o, d) / glm::dot(d, d));
    for (int it = 0; it < 40; ++it) {
        const PatchPoint s = evalPatch(net, x.x, x.y);
        const glm::dmat3 j(s.pu, s.pv, -d);
        if (std::abs(glm::determinant(j)) < 1e-300) return std::nullopt;
        const dvec3 step = glm::inverse(j) * (s.p - (o + x.z * d));
        x -= step;
        if (std::abs(x.x - 0.5) > 1 || std::abs(x.y - 0.5) > 1) return std::nullopt;
        // Steps at the rounding of (u, v, t): converged.
        if (std::abs(step.x) + std::abs(step.y) < 1e-13 &&
            std::abs(step.z) < 1e-13 * (1 + std::abs(x.z))) {
            constexpr double kDomain = 1e-12;
            if (x.x < -kDomain || x.x > 1 + kDomain || x.y < -kDomain || x.y > 1 + kDomain)
                return std::nullopt;
            return x;
        }
    }
    return std::nullopt;
}

// The teapot: each patch halved recursively, alternately in u and v, into
// the pieces whose control points' bounding box the ray crosses, down to
// 1/256 of the patch each way (every crossing of the patch lies in such a
// piece: a Bezier patch lies in the hull of its control points); Newton
// starts at the centre of each such leaf, and the nearest root found wins.
std::optional<OwnHit> teapotHit(const ExactSurface& e, dvec3 o, dvec3 d, double tMin) {
    std::optional<OwnHit> best;
    struct Node {
        BezierPatch net;
        dvec2 origin;
        dvec2 size;
        int depth;
    };
    std::vector<Node> stack;
    for (const BezierPatch& patch : e.patches) {
        stack.push_back({patch, dvec2(0), dvec2(1), 0});
        while (!stack.empty()) {
            const Node n = stack.back();
            stack.pop_back();
            if (!crossesHull(n.net, o, d, tMin, best ? best->t : 1e30)) continue;
            if (n.depth < 16) {
                const bool alongU = n.depth % 2 == 0;
                Node a{{}, n.origin, n.size, n.depth + 1}, b = a;
                halve(n.net, alongU, a.net, b.net);
                (alongU ? a.size.x : a.size.y) /= 2;
                b.size = a.size;
                (alongU ? b.origin.x : b.origin.y) += alongU ? a.size.x : a.size.y;
                stack.push_back(a);
                stack.push_back(b);
                continue;
            }
            const std::optional<dvec3> x = newtonUvt(patch, n.origin + 0.5 * n.size, o, d);
            if (!x || x->z <= tMin || (best && best->t <= x->z)) continue;
            const double u = std::clamp(x->x, 0.0, 1.0), v = std::clamp(x->y, 0.0, 1.0);
            best = OwnHit{x->z, patchNormal(patch, u, v), {u, v}};
        }
    }
    return best;
}

// The first hit of the world ray (o, d) on `object`'s exact surface, the
// normal to world space by the inverse transpose.
struct WorldHit {
    dvec3 position, normal;  // world; normal unit, outward
    dvec2 uv;
};
std::optional<WorldHit> ownHit(const Object& object, dvec3 o, dvec3 d, double tMin) {
    const ExactSurface& e = *object.exact;
    const glm::dmat4 world = ownWorldFromObject(object.transform);
    const glm::dmat4 inverse = glm::inverse(world);
    const dvec3 oo = dvec3(inverse * dvec4(o, 1)), od = glm::dmat3(inverse) * d;
    std::optional<OwnHit> h;
    switch (e.kind) {
        case ExactKind::Sphere:
            h = sphereHit(e, oo, od, tMin);
            break;
        case ExactKind::Cylinder:
            h = cylinderHit(e, oo, od, tMin);
            break;
        case ExactKind::Torus:
            h = torusHit(e, oo, od, tMin);
            break;
        case ExactKind::Teapot:
            h = teapotHit(e, oo, od, tMin);
            break;
        case ExactKind::Faces:
            break;
    }
    if (!h) return std::nullopt;
    const dvec3 n = glm::transpose(glm::dmat3(inverse)) * h->normal;
    return WorldHit{o + h->t * d, glm::normalize(n), h->uv};
}

// The double model at a hit, two-sided as the renderer: N towards the eye's side.
dvec3 ownShade(const Scene& s, const Object& object, const WorldHit& h, dvec3 d) {
    using namespace shading;
    const Material& mat = s.materials[object.mesh.materials[0]];
    f64::ShadingMaterial m = toShadingMaterial<f64::ShadingMaterial>(mat);
    if (mat.texture >= 0)
        m.kd *=
            dvec3(glm::vec3(sampleBilinear(s.textures[std::size_t(mat.texture)], glm::vec2(h.uv))));
    const dvec3 n = glm::dot(h.normal, d) > 0 ? -h.normal : h.normal;
    const dvec3 v = glm::normalize(dvec3(s.camera.position) - h.position);
    const SceneLightsD lights(s, s.render.reflection);
    return f64::shadeSurface(h.position, n, v, m, lights.lights());
}

// ---- accuracy ------------------------------------------------------------------

struct NamedLight {
    const char* name;
    const char* json;
};
// The spot's edge is a smoothstep: a cone edge that jumps would make the
// comparison a test of where two computations round a discontinuity.
const NamedLight kLights[] = {
    {"point", R"({"type": "point", "position": [2, 3, 3], "intensity": 14})"},
    {"directional", R"({"type": "directional", "direction": [-1, -1.5, -1], "intensity": 1.3})"},
    {"spot", R"({"type": "spot", "position": [1.5, 3, 2.5], "direction": [-0.45, -0.9, -0.75],
                 "cutoff_deg": 40, "inner_deg": 20, "intensity": 16})"},
};

std::string accuracyScene(const std::string& object, const char* light, const char* reflection) {
    return std::string(R"({"image": {"width": 128, "height": 128},
      "camera": {"position": [0.3, 2.2, 4.2], "target": [0, 0, 0], "fov_y_deg": 38},
      "ambient": [0.05, 0.05, 0.05],
      "lights": [)") +
           light + R"(],
      "materials": {"m": {"kd": [0.7, 0.5, 0.3], "ks": [0.5, 0.5, 0.5], "ns": 30}},
      "objects": [)" +
           object + R"(],
      "render": {"reflection": ")" +
           reflection + R"("}})";
}

struct Accuracy {
    std::size_t interior = 0;  // pixels compared
    std::size_t coverage = 0;  // interior pixels the test's own intersection misses
    double max = 0, p999 = 0;  // |render - own| / max(own, 1e-3), worst channel
};

// Interior: the pixel's 3x3 neighbourhood all on the object (its id, 0).
bool interior(const Frame& f, int x, int y) {
    if (x < 1 || y < 1 || x + 1 >= f.width || y + 1 >= f.height) return false;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
            if (f.objectId[f.index(x + dx, y + dy)] != 0) return false;
    return true;
}

// The hits at every interior pixel centre of `frame` (geometry only: the
// same for every light and reflection model).
std::vector<std::optional<WorldHit>> ownHits(const Scene& s, const Frame& frame) {
    const CameraModel cam = makeCameraModel(s.camera, s.image.width, s.image.height);
    std::vector<std::optional<WorldHit>> hits(frame.pixelCount());
    for (int y = 0; y < frame.height; ++y)
        for (int x = 0; x < frame.width; ++x) {
            if (!interior(frame, x, y)) continue;
            const Ray r = cam.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
            hits[frame.index(x, y)] =
                ownHit(s.objects[0], dvec3(r.origin), dvec3(r.direction), double(r.tMin));
        }
    return hits;
}

Accuracy compare(const Scene& s, const Frame& f, const std::vector<std::optional<WorldHit>>& hits) {
    const CameraModel cam = makeCameraModel(s.camera, s.image.width, s.image.height);
    Accuracy a;
    std::vector<double> errors;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            if (!interior(f, x, y)) continue;
            ++a.interior;
            const std::optional<WorldHit>& h = hits[f.index(x, y)];
            if (!h) {
                ++a.coverage;
                continue;
            }
            const Ray r = cam.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
            const dvec3 own = ownShade(s, s.objects[0], *h, dvec3(r.direction));
            double e = 0;
            for (int c = 0; c < 3; ++c)
                e = std::max(e, std::abs(double(f.at(x, y)[c]) - own[c]) / std::max(own[c], 1e-3));
            errors.push_back(e);
        }
    if (!errors.empty()) {
        std::sort(errors.begin(), errors.end());
        a.max = errors.back();
        a.p999 = errors[std::min(errors.size() - 1, std::size_t(0.999 * double(errors.size())))];
    }
    return a;
}

struct Primitive {
    const char* name;
    const char* object;  // JSON members, without a transform
    const char* plain;   // its transform
    const char* skewed;  // a rotation with a non-uniform scale: an ellipsoid, an
                         // elliptic cylinder, a squashed torus and teapot
};

const Primitive kSphere{"sphere", R"("type": "sphere", "radius": 1.1)", "{}",
                        R"({"translate": [0.1, -0.1, 0.2], "rotate_deg": [35, 20, -15],
                            "scale": [1.25, 0.7, 1.1]})"};
const Primitive kCylinder{"cylinder", R"("type": "cylinder", "radius": 0.8, "height": 1.6)", "{}",
                          R"({"translate": [0.1, -0.1, 0.2], "rotate_deg": [35, 20, -15],
                              "scale": [1.25, 0.7, 1.1]})"};
const Primitive kTorus{"torus", R"("type": "torus", "major_radius": 1.1, "minor_radius": 0.45)",
                       "{}",
                       R"({"translate": [0.1, -0.1, 0.2], "rotate_deg": [35, 20, -15],
                           "scale": [1.25, 0.7, 1.1]})"};
const Primitive kTeapot{"teapot", R"("type": "teapot", "tessellation": 2)",
                        R"({"translate": [0.1, -0.7, 0], "scale": 0.5})",
                        R"({"translate": [0.1, -0.5, 0.2], "rotate_deg": [35, 20, -15],
                            "scale": [0.62, 0.35, 0.55]})"};

// Every light type with both reflection models, and once textured (the
// uv-grid: u in red, v in green, lines every 1/8, so an error in (u, v)
// shows), for the primitive plain and skewed.
void expectAccurate(const Primitive& p) {
    for (bool skewed : {false, true}) {
        const std::string object = std::string("{") + p.object + R"(, "transform": )" +
                                   (skewed ? p.skewed : p.plain) + R"(, "material": "m"})";
        std::vector<std::optional<WorldHit>> hits;
        for (int run = 0; run < 7; ++run) {
            const bool textured = run == 6;
            const NamedLight& light = kLights[textured ? 0 : run / 2];
            const char* reflection = run % 2 ? "phong" : "blinn-phong";
            const std::string lightName = light.name;
            SCOPED_TRACE(std::string(p.name) + (skewed ? " skewed, " : ", ") + lightName + ", " +
                         reflection + (textured ? ", textured" : ""));
            Scene s =
                loadSceneFromText("exact.json", accuracyScene(object, light.json, reflection));
            if (textured) {
                s.textures.push_back(proceduralTexture("uv-grid", 37, 23));
                s.materials[1].texture = 0;
            }
            raytrace::Timings timings;
            const Frame f = render(s, Shading::Exact, &timings);
            if (hits.empty()) hits = ownHits(s, f);
            const Accuracy a = compare(s, f, hits);
            std::printf(
                "%-8s %-6s %-11s %-11s %-8s interior %5zu, max %.2g, p99.9 %.2g, "
                "fallbacks %zu\n",
                p.name, skewed ? "skewed" : "plain", lightName.c_str(), reflection,
                textured ? "textured" : "", a.interior, a.max, a.p999, timings.exactFallbacks);
            EXPECT_GT(a.interior, 2000u);
            EXPECT_EQ(a.coverage, 0u);
            EXPECT_LE(a.max, 1e-3);
            EXPECT_LE(a.p999, 1e-4);
        }
    }
}

TEST(Exact, SphereAndEllipsoidAgreeWithTheirQuadric) { expectAccurate(kSphere); }
TEST(Exact, CylinderAgreesWithItsQuadricAndCaps) { expectAccurate(kCylinder); }
TEST(Exact, TorusAgreesWithItsDistanceFunction) { expectAccurate(kTorus); }
TEST(Exact, TeapotAgreesWithNewtonOnItsBezierPatches) { expectAccurate(kTeapot); }

// ---- convergence ---------------------------------------------------------------

// Which surface of the exact primitive a pixel shows: the exact frame's
// primitive id (raytracer.h: the cylinder's side 0, caps 1 and 2; the
// teapot's patch), or for a tessellated twin the surface of its triangle
// (makeCylinder: the side's 2 segments triangles, then the top cap's
// segments, then the bottom's; makeTeapot: 2 t^2 triangles a patch).
std::uint32_t surfaceOf(const Object& o, std::uint32_t triangle) {
    const std::size_t n = o.mesh.triangles.size();
    if (o.type == ObjectType::Cylinder) {
        const std::size_t segments = o.exact->caps ? n / 4 : n / 2;
        return triangle < 2 * segments ? 0 : triangle < 3 * segments ? 1 : 2;
    }
    if (o.type == ObjectType::Teapot) return std::uint32_t(triangle / (n / 32));
    return 0;
}

// Shading error: RMS over RGB of `test` - `exact` on the pixels whose 3x3
// neighbourhood shows, in both frames, the object (id 0) and the same
// surface of it. The second condition matters for the teapot alone: its
// spout and handle pierce the body and its lid sits in the rim, so pixels
// surrounded by the teapot in both frames can still show different patches
// there (where the tessellation moves the curves where patches cross: a
// difference of visibility, not of shading).
double shadingRmse(const Frame& exact, const Frame& test, const Object& twin,
                   std::size_t* count = nullptr) {
    double sum = 0;
    std::size_t n = 0;
    auto key = [&](const Frame& f, std::size_t i, bool isExact) -> std::int64_t {
        if (f.objectId[i] != 0) return -1;
        return isExact ? std::int64_t(f.primitiveId[i])
                       : std::int64_t(surfaceOf(twin, f.primitiveId[i]));
    };
    for (int y = 1; y + 1 < exact.height; ++y)
        for (int x = 1; x + 1 < exact.width; ++x) {
            const std::size_t i = exact.index(x, y);
            const std::int64_t k = key(exact, i, true);
            bool inside = k >= 0 && key(test, i, false) == k;
            for (int dy = -1; dy <= 1 && inside; ++dy)
                for (int dx = -1; dx <= 1 && inside; ++dx) {
                    const std::size_t j = exact.index(x + dx, y + dy);
                    inside = key(exact, j, true) == k && key(test, j, false) == k;
                }
            if (!inside) continue;
            for (int c = 0; c < 3; ++c) {
                const double d = double(test.rgba[i][c]) - double(exact.rgba[i][c]);
                sum += d * d;
            }
            ++n;
        }
    if (count) *count = n;
    return n ? std::sqrt(sum / (3.0 * double(n))) : 0.0;
}

// The least-squares slope of log(error) against log(factor).
double logLogSlope(const std::vector<double>& factors, const std::vector<double>& errors) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = double(factors.size());
    for (std::size_t i = 0; i < factors.size(); ++i) {
        const double x = std::log(factors[i]), y = std::log(errors[i]);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::string convergenceScene(const std::string& object, const std::string& camera,
                             const std::string& light, const std::string& material) {
    return R"({"image": {"width": 128, "height": 128}, "camera": )" + camera +
           R"(, "ambient": [0.05, 0.05, 0.05], "lights": [)" + light + R"(], "materials": {"m": )" +
           material + R"(}, "objects": [)" + object +
           R"(], "render": {"reflection": "blinn-phong"}})";
}

const char* kPointLight = R"({"type": "point", "position": [2.5, 3, 3.5], "intensity": 16})";
const char* kShiny = R"({"kd": [0.7, 0.5, 0.3], "ks": [0.4, 0.4, 0.4], "ns": 12})";

// Each twin mode's shading error against the exact image at tessellation
// factors kFactors (LoadOptions::tessellation), both images one sample at
// each pixel centre; the least-squares log-log slope must be that of its
// order: flat first, gouraud and phong second.
void expectConvergence(const char* name, const std::string& scene,
                       const std::vector<double>& kFactors = {4, 8, 16, 32}) {
    const Scene base = loadSceneFromText("convergence.json", scene);
    const Frame exact = render(base, Shading::Exact);
    for (Shading mode : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        std::vector<double> factors, errors;
        std::printf("%-8s %-8s", name, toString(mode));
        for (double f : kFactors) {
            LoadOptions options;
            options.tessellation = f;
            const Scene s = loadSceneFromText("convergence.json", scene, options);
            std::size_t n = 0;
            const double e = shadingRmse(exact, render(s, mode), s.objects[0], &n);
            std::printf("  x%-2g %.3g (%zu px)", f, e, n);
            EXPECT_GT(n, 3000u) << toString(mode) << " x" << f;
            factors.push_back(f);
            errors.push_back(e);
        }
        const double slope = logLogSlope(factors, errors);
        std::printf("  slope %.2f\n", slope);
        if (mode == Shading::Flat) {
            EXPECT_GE(slope, -1.3) << name << " flat";
            EXPECT_LE(slope, -0.7) << name << " flat";
        } else {
            EXPECT_GE(slope, -2.4) << name << " " << toString(mode);
            EXPECT_LE(slope, -1.6) << name << " " << toString(mode);
        }
    }
}

// The factors x4..x32 are where every series is asymptotic: measured
// 2026-12 (shading RMSE at x4 .. x32, fitted slope):
//   sphere   (6 x 3 at x1)  flat 0.0444 .. 0.00553  -1.00   gouraud 0.018 .. 0.000335  -1.92
//                           phong 0.00567 .. 8.9e-05  -2.00
//   cylinder (6 at x1)      flat 0.0206 .. 0.00224  -1.08   gouraud 0.00527 .. 8.62e-05  -1.97
//                           phong 0.00307 .. 5e-05  -1.96
//   torus    (8 x 4 at x1)  flat 0.043 .. 0.00544  -1.00    gouraud 0.0194 .. 0.00034  -1.95
//                           phong 0.0056 .. 8.86e-05  -1.99
//   teapot   (t 1 at x1)    flat 0.0508 .. 0.00665  -0.97   gouraud 0.0316 .. 0.000831  -1.81
//                           phong 0.0194 .. 0.000299  -2.00
// x1..x2 are not asymptotic (the sphere's phong falls x3.4 from x1 to x2,
// its gouraud x2.9; the teapot's gouraud x2.2). The teapot's gouraud is the
// slowest: from x8 on its steps are x5.0, x2.9 and (x32 to x64) x3.2, local
// slopes -2.3, -1.55, -1.66.
TEST(ExactConvergence, Sphere) {
    expectConvergence(
        "sphere",
        convergenceScene(R"({"type": "sphere", "segments": 6, "rings": 3, "material": "m"})",
                         R"({"position": [0.4, 1.2, 3.6], "target": [0, 0, 0], "fov_y_deg": 38})",
                         kPointLight, kShiny));
}

// The cylinder is tessellated around its axis only (one quad from cap to
// cap, makeCylinder): where the shading varies along the axis (a point
// light, a highlight), flat and gouraud keep that error at every factor
// (measured under kPointLight with kShiny: flat 0.107, gouraud 0.067 RMSE at
// x4 through x32). So: a directional light, a matte material and an eye at
// half height, which sees the side alone (no cap) and a colour constant
// along the axis; the light from the eye's side keeps the terminator, where
// max(N.L, 0) has a kink, out of view.
TEST(ExactConvergence, Cylinder) {
    expectConvergence(
        "cylinder",
        convergenceScene(
            R"({"type": "cylinder", "radius": 1, "height": 3, "segments": 6, "material": "m"})",
            R"({"position": [0, 0, 3.8], "target": [0, 0, 0], "fov_y_deg": 40})",
            R"({"type": "directional", "direction": [0, -0.5, -1], "intensity": 1.2})",
            R"({"kd": [0.7, 0.5, 0.3], "ks": [0, 0, 0]})"));
}

TEST(ExactConvergence, Torus) {
    expectConvergence(
        "torus",
        convergenceScene(R"({"type": "torus", "minor_radius": 0.45, "segments": 8, "rings": 4,
                             "material": "m", "transform": {"rotate_deg": [50, 0, 0]}})",
                         R"({"position": [0, 0.5, 3.8], "target": [0, 0, 0], "fov_y_deg": 40})",
                         kPointLight, kShiny));
}

TEST(ExactConvergence, Teapot) {
    expectConvergence(
        "teapot",
        convergenceScene(R"({"type": "teapot", "tessellation": 1, "material": "m",
                             "transform": {"translate": [0.1, -0.7, 0], "scale": 0.5}})",
                         R"({"position": [0.3, 1.8, 3.6], "target": [0, 0, 0], "fov_y_deg": 38})",
                         kPointLight, kShiny));
}

// ---- what exact means elsewhere ------------------------------------------------

// Planes, cubes and OBJ meshes have no truer surface than their triangles:
// exact renders them as phong does, bit for bit.
TEST(Exact, FlatFacesAndMeshesAreTheirOwnReference) {
    const std::string obj = std::string(SHADEDIFF_SOURCE_DIR) + "/scenes/models/cornell-box.obj";
    const std::string text = R"({"image": {"width": 64, "height": 64},
      "camera": {"position": [1.5, 2, 4], "target": [0, 0.3, 0]},
      "lights": [{"type": "point", "position": [2, 3, 3], "intensity": 12}],
      "objects": [{"type": "plane", "size": [4, 4], "subdivisions": 3},
                  {"type": "cube", "size": 0.8, "transform": {"translate": [-0.6, 0.4, 0],
                                                              "rotate_deg": [0, 30, 0]}},
                  {"type": "mesh", "file": ")" +
                             obj + R"(",
                   "transform": {"translate": [0.3, 0, -0.6], "scale": 0.0015}}]})";
    const Scene s = loadSceneFromText("flat.json", text);
    const Frame exact = render(s, Shading::Exact), phong = render(s, Shading::Phong);
    EXPECT_EQ(std::memcmp(exact.rgba.data(), phong.rgba.data(), exact.rgba.size() * 16), 0);
    EXPECT_EQ(exact.objectId, phong.objectId);
    EXPECT_EQ(exact.primitiveId, phong.primitiveId);
    std::size_t seen[3] = {0, 0, 0};
    for (std::uint32_t id : exact.objectId)
        if (id < 3) ++seen[id];
    for (std::size_t n : seen) EXPECT_GT(n, 50u);
}

// Primitive ids on exact surfaces (raytracer.h): the cylinder's side 0, its
// cap at +Y 1 (seen from above), the teapot's patch (0..31), the sphere 0;
// depth is the exact hit's.
TEST(Exact, PrimitiveIdsNameTheSurfacePart) {
    const Scene s = loadSceneFromText("ids.json", R"({"image": {"width": 96, "height": 64},
      "camera": {"position": [0, 3, 5], "target": [0, 0.3, 0], "fov_y_deg": 40},
      "lights": [{"type": "directional", "direction": [0, -1, -1]}],
      "objects": [{"type": "cylinder", "radius": 0.6, "height": 1.2,
                   "transform": {"translate": [-1.6, 0, 0]}},
                  {"type": "teapot", "transform": {"scale": 0.4}},
                  {"type": "sphere", "radius": 0.6, "center": [1.6, 0.3, 0]}]})");
    const Frame f = render(s, Shading::Exact);
    std::set<std::uint32_t> ids[3];
    for (std::size_t i = 0; i < f.pixelCount(); ++i)
        if (f.objectId[i] < 3) ids[f.objectId[i]].insert(f.primitiveId[i]);
    EXPECT_EQ(ids[0], (std::set<std::uint32_t>{0, 1}));  // side and top cap; the bottom is hidden
    EXPECT_GE(ids[1].size(), 12u);                       // many patches, each an id below 32
    EXPECT_LT(*ids[1].rbegin(), 32u);
    EXPECT_EQ(ids[2], (std::set<std::uint32_t>{0}));
    // The sphere's centre pixel column: its depth is the ray's distance to
    // the analytic sphere along the view axis, to float precision.
    const CameraModel cam = makeCameraModel(s.camera, s.image.width, s.image.height);
    const Object& sphere = s.objects[2];
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            if (f.objectId[f.index(x, y)] != 2) continue;
            const Ray r = cam.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
            const auto h = ownHit(sphere, dvec3(r.origin), dvec3(r.direction), r.tMin);
            if (!h) continue;  // a silhouette pixel the test's school formula rounds away
            EXPECT_NEAR(f.depth[f.index(x, y)], cam.viewDepth(glm::vec3(h->position)),
                        2e-6 * f.depth[f.index(x, y)]);
        }
}

// Deterministic: the same bits for any thread count, the teapot included.
TEST(Exact, DeterministicAcrossThreadCounts) {
    const Scene s = loadScene("builtin:teapot.json");
    raytrace::Options o;
    o.render = s.render;
    o.render.shading = Shading::Exact;
    o.width = 96, o.height = 72;
    o.threads = 1;
    const Frame one = raytrace::render(s, o);
    o.threads = 2;
    const Frame two = raytrace::render(s, o);
    EXPECT_EQ(std::memcmp(one.rgba.data(), two.rgba.data(), one.rgba.size() * 16), 0);
    EXPECT_EQ(std::memcmp(one.depth.data(), two.depth.data(), one.depth.size() * 4), 0);
    EXPECT_EQ(one.primitiveId, two.primitiveId);
}

// A translucent exact torus in front of a plane: the compositing path (each
// further hit along the ray, exact surfaces included) against phong on a
// fine tessellation, which it must approach.
TEST(Exact, TranslucentExactSurfacesComposite) {
    const std::string text = R"({"image": {"width": 96, "height": 96},
      "camera": {"position": [0, 1.5, 3.5], "target": [0, 0, 0], "fov_y_deg": 40},
      "lights": [{"type": "point", "position": [2, 3, 3], "intensity": 12}],
      "materials": {"glass": {"kd": [0.2, 0.6, 0.8], "ks": [0.5, 0.5, 0.5], "ns": 40, "d": 0.4}},
      "objects": [{"type": "plane", "size": [6, 6], "transform": {"translate": [0, -0.6, 0]}},
                  {"type": "torus", "minor_radius": 0.35, "segments": 384, "rings": 192,
                   "material": "glass", "transform": {"rotate_deg": [60, 0, 0]}}]})";
    const Scene s = loadSceneFromText("glass.json", text);
    const Frame exact = render(s, Shading::Exact), phong = render(s, Shading::Phong);
    const Scene opaque = [&] {
        Scene o = s;
        o.materials[1].d = 1;
        return o;
    }();
    const Frame solid = render(opaque, Shading::Exact);
    // Away from the torus' silhouettes in both: all 3x3 on the torus (id 1).
    auto onTorus = [](const Frame& f, int x, int y) {
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
                if (f.objectId[f.index(x + dx, y + dy)] != 1) return false;
        return true;
    };
    double worst = 0, seeThrough = 0;
    for (int y = 1; y + 1 < exact.height; ++y)
        for (int x = 1; x + 1 < exact.width; ++x) {
            if (!onTorus(exact, x, y) || !onTorus(phong, x, y)) continue;
            const std::size_t i = exact.index(x, y);
            for (int c = 0; c < 3; ++c) {
                worst = std::max(worst, double(std::abs(exact.rgba[i][c] - phong.rgba[i][c])));
                seeThrough =
                    std::max(seeThrough, double(std::abs(exact.rgba[i][c] - solid.rgba[i][c])));
            }
        }
    std::printf("translucent torus: exact vs phong (384 x 192) max %.3g, vs opaque %.3g\n", worst,
                seeThrough);
    // Measured: 1.3e-4 from phong on 384 x 192 (the tessellation's own
    // error, four layers deep), 0.52 from the opaque torus.
    EXPECT_GT(seeThrough, 0.05);  // the layers behind show
    EXPECT_LT(worst, 2e-3);
}

}  // namespace
}  // namespace shadediff
