#include "raytrace/raytracer.h"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <glm/gtc/constants.hpp>

#include "raytrace/codegen.h"
#include "raytrace/exact_geometry.h"
#include "src/scene/camera.h"
#include "src/shading/model.h"
#include "src/util/clock.h"
#include "src/util/error.h"

namespace shadediff::raytrace {
namespace {

using namespace shading::f32;
using shading::toShadingMaterial;

// Embree wants denormals flushed on every thread that traverses.
void setFlushToZero() {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

// Restores the calling thread's flush-to-zero and denormals-are-zero modes
// when render() returns: render() sets them for Embree, and what the caller
// computes afterwards on that thread (the model's float path, llvmpipe's
// GLSL: `shadediff stability` after a render in one process) must not find
// denormals flushed.
class FloatModeScope {
public:
    ~FloatModeScope() {
        _MM_SET_FLUSH_ZERO_MODE(ftz_);
        _MM_SET_DENORMALS_ZERO_MODE(daz_);
    }

private:
    unsigned ftz_ = _MM_GET_FLUSH_ZERO_MODE(), daz_ = _MM_GET_DENORMALS_ZERO_MODE();
};

// Embree intersects in float, and its triangle test forms products of three
// coordinates (t = v0 . (e1 x e2) over a determinant): past about 7e12 world
// units they overflow and a triangle is missed; far below 1 they lose
// themselves in denormals. So the scene enters Embree scaled into a range
// of its own, world space times a power of two (exact: no coordinate, ray
// or t changes but by its exponent, and every hit is the one world space
// would give) chosen from the largest coordinate m: 1 for m in [2^-24, 2^24]
// (every ordinary scene, untouched), else 2^-e with 2^e <= m < 2^(e+1).
float embreeScale(const Scene& scene) {
    float m = 0.0f;
    for (const Object& o : scene.objects)
        for (const glm::vec3& p : o.mesh.positions)
            m = std::max({m, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    if (!(m > 0.0f) || !std::isfinite(m) || (m >= 0x1p-24f && m <= 0x1p24f)) return 1.0f;
    return std::ldexp(1.0f, -std::ilogb(m));
}

// Owns the Embree device and scene; turns Embree errors into Error.
class EmbreeScene {
public:
    // `exact`: objects with a curved exact surface (sphere, cylinder, torus,
    // teapot) enter as that surface (user geometry); all others, and every
    // object otherwise, as their triangles.
    EmbreeScene(const Scene& scene, bool exact, int threads) {
        device_ = keptDevice(threads);
        rtcSetDeviceErrorFunction(device_, &EmbreeScene::onError, this);
        scene_ = rtcNewScene(device_);
        // Robust traversal: no ray slips through a shared edge (watertight),
        // at a small cost. Medium quality: a one-shot render of ~1M rays
        // amortises the SAH build (low is meant for per-frame rebuilds).
        rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
        rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
        scale_ = embreeScale(scene);
        shapes_.resize(scene.objects.size());
        geometries_.resize(scene.objects.size());
        for (std::size_t id = 0; id < scene.objects.size(); ++id) {
            const Object& o = scene.objects[id];
            RTCGeometry g = nullptr;
            if (exact && o.exact && o.exact->kind != ExactKind::Faces) {
                shapes_[id] = std::make_unique<ExactShape>(*o.exact);
                geometries_[id] = {shapes_[id].get(), scale_};
                g = newExactGeometry(device_, geometries_[id]);
                if (!g) check("creating an exact surface");
            } else {
                g = meshGeometry(o.mesh);
            }
            if (!g) continue;
            rtcCommitGeometry(g);
            rtcAttachGeometryByID(scene_, g, unsigned(id));
            rtcReleaseGeometry(g);
        }
        rtcCommitScene(scene_);
        check("building the scene");
    }
    ~EmbreeScene() {
        if (scene_) rtcReleaseScene(scene_);
        if (device_) {
            rtcSetDeviceErrorFunction(device_, nullptr, nullptr);
            rtcReleaseDevice(device_);
        }
    }
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    RTCScene handle() const { return scene_; }
    // Embree's space is world space times this (embreeScale): ray origins and
    // t go in multiplied by it and t comes out divided by it.
    float scale() const { return scale_; }

    // Whether geometry `geomID` is an exact surface (its hits come as ExactRecords).
    bool isExact(unsigned geomID) const {
        return geomID < shapes_.size() && shapes_[geomID] != nullptr;
    }

    void check(const char* what) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_.empty())
            throw Error(ExitCode::RenderFailure,
                        "raytrace: Embree failed " + std::string(what) + ": " + error_);
    }

private:
    // This thread's Embree device for `threads` (0: all cores), retained for
    // the caller: made once per thread and thread count and kept until the
    // thread ends, so a suite or a sweep does not pay for a device (and its
    // TBB arena) per render. One thread uses it at a time, so the error
    // function can name the scene being built.
    static RTCDevice keptDevice(int threads) {
        struct Kept {
            std::vector<std::pair<int, RTCDevice>> devices;
            ~Kept() {
                for (auto& [n, d] : devices) rtcReleaseDevice(d);
            }
        };
        thread_local Kept kept;
        for (auto& [n, d] : kept.devices)
            if (n == threads) {
                rtcRetainDevice(d);
                return d;
            }
        const std::string config = threads > 0 ? "threads=" + std::to_string(threads) : "";
        RTCDevice d = rtcNewDevice(config.empty() ? nullptr : config.c_str());
        if (!d)
            throw Error(ExitCode::RenderFailure, "raytrace: cannot create the Embree device: " +
                                                     errorName(rtcGetDeviceError(nullptr)));
        kept.devices.emplace_back(threads, d);
        rtcRetainDevice(d);
        return d;
    }

    static std::string errorName(RTCError e) {
        switch (e) {
            case RTC_ERROR_NONE:
                return "no error";
            case RTC_ERROR_INVALID_ARGUMENT:
                return "invalid argument";
            case RTC_ERROR_INVALID_OPERATION:
                return "invalid operation";
            case RTC_ERROR_OUT_OF_MEMORY:
                return "out of memory";
            case RTC_ERROR_UNSUPPORTED_CPU:
                return "unsupported CPU";
            case RTC_ERROR_CANCELLED:
                return "cancelled";
            default:
                return "unknown error";
        }
    }
    static void onError(void* self, RTCError code, const char* message) {
        auto* s = static_cast<EmbreeScene*>(self);
        std::lock_guard<std::mutex> lock(s->mutex_);
        if (s->error_.empty())
            s->error_ = errorName(code) + (message ? std::string(" (") + message + ")" : "");
    }

    RTCGeometry meshGeometry(const Mesh& mesh) {
        if (mesh.triangles.empty() || mesh.positions.empty()) return nullptr;
        RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                              RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                              mesh.positions.size()));
        auto* t = static_cast<unsigned*>(
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(unsigned), mesh.triangles.size()));
        if (!v || !t) {
            rtcReleaseGeometry(g);
            check("allocating a mesh");
            return nullptr;
        }
        for (std::size_t i = 0; i < mesh.positions.size(); ++i)
            for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.positions[i][k] * scale_;
        for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
            for (int k = 0; k < 3; ++k) t[3 * i + k] = mesh.triangles[i][k];
        return g;
    }

    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    float scale_ = 1.0f;
    std::vector<std::unique_ptr<ExactShape>> shapes_;  // by object id; null: triangles
    std::vector<ExactGeometry> geometries_;            // by object id, Embree's user data
    std::mutex mutex_;
    std::string error_;
};

// Colours that gouraud and flat shading compute once per render: per vertex
// (gouraud) or per triangle (flat), for the front and the back side. Where
// the material is textured, the texel multiplies kd per pixel: the model is
// linear in kd, so I = rest + texel * (full - rest) with `full` evaluated
// with the material's kd and `rest` with kd = 0 (OpenGL's separate specular
// colour, exactly). frontRest/backRest are empty for untextured objects.
struct PrecomputedColours {
    std::vector<glm::vec3> front, back;
    std::vector<glm::vec3> frontRest, backRest;
};

// Everything a hit needs, prepared once per render.
class Shader {
public:
    Shader(const Scene& scene, const Options& options, const CameraModel& camera)
        : scene_(scene),
          settings_(options.render),
          eye_(camera.eye),
          lights_(scene, options.render.reflection) {
        for (const Material& m : scene.materials) {
            materials_.push_back(toShadingMaterial<ShadingMaterial>(m));
            textures_.push_back(m.texture >= 0 ? &scene.textures[std::size_t(m.texture)] : nullptr);
        }
        if (settings_.shading == Shading::Gouraud || settings_.shading == Shading::Flat)
            precompute();
    }

    // The model at P with unit normal N (already facing-corrected); a
    // textured material's kd is multiplied by its texel at `uv`.
    SHADEDIFF_FLATTEN glm::vec3 shade(glm::vec3 P, glm::vec3 N, std::uint32_t material,
                                      glm::vec2 uv) const {
        const std::size_t i = material < materials_.size() ? material : 0;
        if (!textures_[i]) return evaluate(P, N, materials_[i]);
        ShadingMaterial m = materials_[i];
        m.kd *= glm::vec3(sampleTexture(textures_[i], uv));
        return evaluate(P, N, m);
    }

    float opacity(std::uint32_t material) const {
        return scene_.materials[material < scene_.materials.size() ? material : 0].d;
    }

    // The texel that multiplies kd, or nothing for an untextured material.
    const Texture* texture(std::uint32_t material) const {
        return textures_[material < textures_.size() ? material : 0];
    }

    const PrecomputedColours& colours(std::size_t object) const { return colours_[object]; }

private:
    glm::vec3 evaluate(glm::vec3 P, glm::vec3 N, const ShadingMaterial& m) const {
        return shadeSurface(P, N, viewVector(eye_, P, N), m, lights_.lights());
    }

    // The untextured colour and, for a textured material, the part without kd.
    void shadeSplit(glm::vec3 P, glm::vec3 N, std::uint32_t material, glm::vec3& full,
                    glm::vec3* rest) const {
        const std::size_t i = material < materials_.size() ? material : 0;
        full = evaluate(P, N, materials_[i]);
        if (!rest) return;
        ShadingMaterial m = materials_[i];
        m.kd = Vec3(0.0f);
        *rest = textures_[i] ? evaluate(P, N, m) : full;
    }

    void precompute() {
        colours_.resize(scene_.objects.size());
        tbb::parallel_for(std::size_t(0), scene_.objects.size(), [&](std::size_t id) {
            setFlushToZero();
            const Mesh& mesh = scene_.objects[id].mesh;
            PrecomputedColours& out = colours_[id];
            bool textured = false;
            for (std::uint32_t m : mesh.materials) textured = textured || texture(m);
            const bool gouraud = settings_.shading == Shading::Gouraud;
            const std::size_t n = gouraud ? mesh.positions.size() : mesh.triangles.size();
            out.front.resize(n);
            out.back.resize(n);
            if (textured) {
                out.frontRest.resize(n);
                out.backRest.resize(n);
            }
            auto rest = [&](std::vector<glm::vec3>& v, std::size_t i) {
                return textured ? &v[i] : nullptr;
            };
            if (gouraud) {
                const std::vector<std::uint32_t> vertexMaterial = vertexMaterials(mesh);
                for (std::size_t v = 0; v < n; ++v) {
                    glm::vec3 normal = mesh.normals[v];
                    shadeSplit(mesh.positions[v], facingNormal(normal, false, settings_.twoSided),
                               vertexMaterial[v], out.front[v], rest(out.frontRest, v));
                    shadeSplit(mesh.positions[v], facingNormal(normal, true, settings_.twoSided),
                               vertexMaterial[v], out.back[v], rest(out.backRest, v));
                }
            } else {
                for (std::size_t t = 0; t < n; ++t) {
                    const glm::uvec3& tri = mesh.triangles[t];
                    glm::vec3 a = mesh.positions[tri.x], b = mesh.positions[tri.y],
                              c = mesh.positions[tri.z];
                    glm::vec3 centroid = (a + b + c) / 3.0f;
                    glm::vec3 face = faceNormal(a, b, c, glm::vec3(0, 1, 0));
                    shadeSplit(centroid, facingNormal(face, false, settings_.twoSided),
                               mesh.materials[t], out.front[t], rest(out.frontRest, t));
                    shadeSplit(centroid, facingNormal(face, true, settings_.twoSided),
                               mesh.materials[t], out.back[t], rest(out.backRest, t));
                }
            }
        });
    }

    const Scene& scene_;
    RenderSettings settings_;
    glm::vec3 eye_;
    shading::SceneLightsF lights_;
    std::vector<ShadingMaterial> materials_;
    std::vector<const Texture*> textures_;  // per material; null: untextured
    std::vector<PrecomputedColours> colours_;
};

struct Sample {
    glm::vec3 colour;
    float alpha = 1.0f;  // the hit material's opacity d (1 for the background)
    bool hit = false;
    float depth = std::numeric_limits<float>::infinity();
    glm::vec3 normal{0.0f};
    std::uint32_t objectId = kNoHit, primitiveId = kNoHit;
};

class Tracer {
public:
    Tracer(const Scene& scene, const Options& options, const CameraModel& camera,
           const EmbreeScene& embree, const Shader& shader)
        : scene_(scene),
          settings_(options.render),
          camera_(camera),
          embree_(embree),
          shader_(shader) {}

    // Up to 16 coherent rays as one packet (primary rays from a 4x4 pixel
    // block traverse the BVH together, which is where packets pay).
    SHADEDIFF_FLATTEN SHADEDIFF_CLONES void trace16(const glm::vec2* pixel, int count,
                                                    Sample* out) const {
        alignas(64) RTCRayHit16 rh;
        alignas(64) int valid[16];
        Ray rays[16];
        for (int i = 0; i < 16; ++i) {
            valid[i] = i < count ? -1 : 0;
            // Made in place (the callee writes rays[i]) and read back field by
            // field: a copy of the returned struct read it in 16-byte loads
            // over the callee's 4-byte stores, a store-forwarding stall that
            // was 6% of the render time of the Cornell box.
            if (i < count)
                ::new (&rays[i]) Ray(camera_.primaryRay(pixel[i].x, pixel[i].y));
            else
                rays[i] = Ray{};
            const Ray& r = rays[i];
            const float scale = embree_.scale();
            rh.ray.org_x[i] = r.origin.x * scale, rh.ray.org_y[i] = r.origin.y * scale,
            rh.ray.org_z[i] = r.origin.z * scale;
            rh.ray.dir_x[i] = r.direction.x, rh.ray.dir_y[i] = r.direction.y,
            rh.ray.dir_z[i] = r.direction.z;
            rh.ray.tnear[i] = r.tMin * scale;
            rh.ray.tfar[i] = r.tMax * scale;
            rh.ray.time[i] = 0.0f;
            rh.ray.mask[i] = 0xFFFFFFFFu;
            rh.ray.id[i] = unsigned(i);
            rh.ray.flags[i] = 0;
            rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
        }
        ExactContext context;
        context.embree.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        rtcIntersect16(valid, embree_.handle(), &context.embree, &rh);
        TriangleSetup triangle;
        const float unscale = 1.0f / embree_.scale();  // exact: a power of two
        for (int i = 0; i < count; ++i) {
            const float t = rh.ray.tfar[i] * unscale;
            out[i] = shade(rays[i],
                           {rh.hit.geomID[i], rh.hit.primID[i], rh.hit.u[i], rh.hit.v[i], t,
                            exactHit(context, unsigned(i), rh.hit.geomID[i])},
                           triangle);
            if (out[i].hit && out[i].alpha < 1.0f) composite(rays[i], t, out[i]);
        }
    }

    // Samples whose teapot hit fell back to a chord (exact_surface.h, ExactHit::converged).
    std::size_t fallbacks() const { return fallbacks_.load(); }

private:
    struct Hit {
        unsigned geomID, primID;
        float u, v;             // Embree's barycentrics (triangles)
        float t;                // world units along the ray
        const ExactHit* exact;  // an exact surface's hit in double, or null (triangles)
    };

    // What shadeTriangle needs of one triangle that depends on the triangle
    // alone, gathered at its first hit and reused while the next rays (of a
    // packet: neighbouring pixels) hit the same one. Values exactly as
    // shadeTriangle would compute them per ray.
    struct TriangleSetup {
        unsigned geomID = RTC_INVALID_GEOMETRY_ID, primID = 0;  // whose; invalid: none yet
        glm::uvec3 tri{0};
        glm::vec3 p0{0.0f}, p1{0.0f}, p2{0.0f};  // world space
        glm::dvec3 d0{0.0}, e1{0.0}, e2{0.0};    // p0, p1 - p0, p2 - p0 in double
        glm::dvec3 n{0.0};                       // e1 x e2
        double nn = 0.0;                         // n.n
        double inverseNn = 0.0;                  // 1 / n.n (0 when n.n is 0)
        glm::vec3 ng{0.0f};       // (p1 - p0) x (p2 - p0) in float: decides the facing
        glm::vec3 face{0.0f};     // faceNormal: ng / |ng|; 0 when degenerate
        bool degenerate = false;  // ng too short to have a direction
        float opacity = 1.0f;
    };

    static const ExactHit* exactHit(const ExactContext& context, unsigned ray, unsigned geomID) {
        const ExactRecord& r = context.records[ray];
        return geomID != RTC_INVALID_GEOMETRY_ID && r.geomID == geomID ? &r.hit : nullptr;
    }

    // A first hit on a surface with d < 1: every further hit along the ray,
    // composited front to back ("over": colour += T d c, T *= 1 - d), then
    // the background with what is left — the exact answer the rasterizer's
    // sorted blending approximates. Each next hit is searched from just past
    // the last (t + 1e-5 t + 1e-6 world units: surfaces closer together than
    // that along the ray count as one). At most kMaxLayers surfaces. The
    // AOVs stay those of the first hit.
    void composite(const Ray& ray, float t, Sample& s) const {
        constexpr int kMaxLayers = 256;
        glm::vec3 c = s.alpha * s.colour;
        float transmitted = 1.0f - s.alpha;
        bool background = false;  // the ray left the scene: the background is in `c`
        const float scale = embree_.scale(), unscale = 1.0f / scale;
        for (int layer = 1; layer < kMaxLayers && transmitted > 0.0f; ++layer) {
            RTCRayHit rh;
            rh.ray.org_x = ray.origin.x * scale, rh.ray.org_y = ray.origin.y * scale,
            rh.ray.org_z = ray.origin.z * scale;
            rh.ray.dir_x = ray.direction.x, rh.ray.dir_y = ray.direction.y,
            rh.ray.dir_z = ray.direction.z;
            rh.ray.tnear = (t + 1e-5f * t + 1e-6f) * scale;
            rh.ray.tfar = ray.tMax * scale;
            rh.ray.time = 0.0f;
            rh.ray.mask = 0xFFFFFFFFu;
            rh.ray.id = 0;
            rh.ray.flags = 0;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            if (!(rh.ray.tnear < rh.ray.tfar)) break;
            ExactContext context;
            rtcIntersect1(embree_.handle(), &context.embree, &rh);
            TriangleSetup triangle;
            const Sample next = shade(ray,
                                      {rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v,
                                       rh.ray.tfar * unscale, exactHit(context, 0, rh.hit.geomID)},
                                      triangle);
            c += transmitted * next.alpha * next.colour;
            transmitted *= 1.0f - next.alpha;
            if (!next.hit) {
                background = true;
                break;
            }
            t = rh.ray.tfar * unscale;
        }
        // Out of layers (or of ray) with light still coming through: the background.
        if (!background && transmitted > 0.0f) c += transmitted * scene_.image.background;
        s.colour = c;
    }

    // `triangle`: the setup of the last triangle shaded (kept by the caller across rays).
    Sample shade(const Ray& ray, const Hit& hit, TriangleSetup& triangle) const {
        Sample s;
        if (hit.geomID == RTC_INVALID_GEOMETRY_ID) {
            s.colour = scene_.image.background;
            return s;
        }
        s.hit = true;
        s.objectId = hit.geomID;
        s.primitiveId = hit.primID;
        const Object& object = scene_.objects[hit.geomID];
        glm::vec3 P;
        if (embree_.isExact(hit.geomID)) {
            if (!hit.exact)
                throw Error(ExitCode::RenderFailure,
                            "raytrace: an exact surface's hit came without its record");
            P = shadeExact(object, ray, *hit.exact, s);
        } else {
            P = shadeTriangle(object, ray, hit, triangle, s);
        }
        s.depth = camera_.viewDepth(P);
        return s;
    }

    // Each shades the hit into `s` and returns the world-space hit point.
    // An exact surface: the hit point, normal and (u, v) refined in double
    // (exact_surface.h), shaded there; back-facing by the true normal.
    glm::vec3 shadeExact(const Object& o, const Ray& ray, const ExactHit& hit, Sample& s) const {
        if (!hit.converged) ++fallbacks_;
        const bool back = glm::dot(hit.normal, glm::dvec3(ray.direction)) > 0.0;
        const glm::vec3 N = facingNormal(glm::vec3(hit.normal), back, settings_.twoSided);
        const glm::vec3 P(hit.position);
        s.primitiveId = hit.primitive;
        s.normal = N;
        const std::uint32_t material = o.mesh.materials.empty() ? 0 : o.mesh.materials[0];
        s.colour = shader_.shade(P, N, material, glm::vec2(hit.uv));
        s.alpha = shader_.opacity(material);
        return P;
    }

    glm::vec3 shadeTriangle(const Object& o, const Ray& ray, const Hit& hit, TriangleSetup& c,
                            Sample& s) const {
        const Mesh& m = o.mesh;
        const std::uint32_t t = hit.primID;
        if (c.geomID != hit.geomID || c.primID != t) {
            c.geomID = hit.geomID;
            c.primID = t;
            c.tri = m.triangles[t];
            c.p0 = m.positions[c.tri.x], c.p1 = m.positions[c.tri.y], c.p2 = m.positions[c.tri.z];
            c.d0 = glm::dvec3(c.p0);
            c.e1 = glm::dvec3(c.p1) - c.d0;
            c.e2 = glm::dvec3(c.p2) - c.d0;
            c.n = glm::cross(c.e1, c.e2);
            c.nn = glm::dot(c.n, c.n);
            c.inverseNn = c.nn > 0.0 ? 1.0 / c.nn : 0.0;
            c.ng = glm::cross(c.p1 - c.p0, c.p2 - c.p0);
            // The model's own normalisation, at any scale (0: no direction).
            c.face = faceNormal(c.p0, c.p1, c.p2, glm::vec3(0.0f));
            c.degenerate = c.face == glm::vec3(0.0f);
            c.opacity = shader_.opacity(m.materials[t]);
        }
        const glm::uvec3 tri = c.tri;
        // The hit's world-space barycentrics (perspective-correct by
        // construction): P = (1 - u - v) p0 + u p1 + v p2. Embree's u, v come
        // from float 2D edge functions whose relative error grows with the
        // triangle's aspect ratio (~6e-8 x aspect: a 1e6 sliver put P 4% of a
        // colour off, tests/extremes_test.cpp), so they are recomputed in
        // double, where that error is 1e-10: the ray meets the triangle's plane
        // at t = (p0 - o).n / d.n, and u, v are sub-triangle areas over n.n.
        // Embree still decides which triangle is hit. Grazing rays keep Embree's.
        const glm::vec3 p0 = c.p0, p1 = c.p1, p2 = c.p2;
        glm::vec3 b(1.0f - hit.u - hit.v, hit.u, hit.v);
        glm::vec3 P = b.x * p0 + b.y * p1 + b.z * p2;
        {
            const glm::dvec3 &d0 = c.d0, &e1 = c.e1, &e2 = c.e2, &n = c.n;
            const glm::dvec3 o(ray.origin), d(ray.direction);
            const double nn = c.nn, dn = glm::dot(d, n);
            if (nn > 0.0 && std::abs(dn) > 1e-12 * std::sqrt(nn * glm::dot(d, d))) {
                const glm::dvec3 q = o + (glm::dot(d0 - o, n) / dn) * d - d0;
                const double u = glm::dot(glm::cross(q, e2), n) * c.inverseNn;
                const double v = glm::dot(glm::cross(e1, q), n) * c.inverseNn;
                b = glm::vec3(glm::dvec3(1.0 - u - v, u, v));
                P = glm::vec3(d0 + u * e1 + v * e2);
            }
        }
        const bool back = glm::dot(c.ng, ray.direction) > 0.0f;
        const glm::vec3 face = c.degenerate ? -ray.direction : c.face;
        const glm::vec3 smooth = safeNormalize(
            b.x * m.normals[tri.x] + b.y * m.normals[tri.y] + b.z * m.normals[tri.z], face);
        s.alpha = c.opacity;
        // Texture coordinates, perspective-correct (world-space barycentrics).
        const glm::vec2 uv =
            m.texcoords.empty()
                ? glm::vec2(0.0f)
                : b.x * m.texcoords[tri.x] + b.y * m.texcoords[tri.y] + b.z * m.texcoords[tri.z];
        switch (settings_.shading) {
            case Shading::Flat: {
                const PrecomputedColours& c = shader_.colours(hit.geomID);
                s.colour = back ? c.back[t] : c.front[t];
                if (const Texture* tex = shader_.texture(m.materials[t])) {
                    const glm::vec3 rest = back ? c.backRest[t] : c.frontRest[t];
                    s.colour = texturedColour(rest, s.colour, glm::vec3(sampleTexture(tex, uv)));
                }
                s.normal = facingNormal(face, back, settings_.twoSided);
                break;
            }
            case Shading::Gouraud: {
                const PrecomputedColours& c = shader_.colours(hit.geomID);
                const std::vector<glm::vec3>& vc = back ? c.back : c.front;
                glm::vec3 w = b;
                if (settings_.interpolation == Interpolation::Screen) {
                    // noperspective: weights linear in screen space, b_i / w_i renormalised
                    // (w_i = the vertex's eye-space depth, the clip-space w).
                    w = b / glm::vec3(camera_.viewDepth(p0), camera_.viewDepth(p1),
                                      camera_.viewDepth(p2));
                    w /= (w.x + w.y + w.z);
                }
                s.colour = w.x * vc[tri.x] + w.y * vc[tri.y] + w.z * vc[tri.z];
                if (!c.frontRest.empty()) {
                    // Interpolated like the full colour; the texel (of the pixel's
                    // triangle material) multiplies the kd part.
                    const std::vector<glm::vec3>& vr = back ? c.backRest : c.frontRest;
                    const glm::vec3 rest = w.x * vr[tri.x] + w.y * vr[tri.y] + w.z * vr[tri.z];
                    if (const Texture* tex = shader_.texture(m.materials[t]))
                        s.colour =
                            texturedColour(rest, s.colour, glm::vec3(sampleTexture(tex, uv)));
                }
                s.normal = facingNormal(smooth, back, settings_.twoSided);
                break;
            }
            case Shading::Phong:
            case Shading::Exact: {
                glm::vec3 N = facingNormal(smooth, back, settings_.twoSided);
                s.normal = N;
                s.colour = shader_.shade(P, N, m.materials[t], uv);
                break;
            }
        }
        return P;
    }

    const Scene& scene_;
    RenderSettings settings_;
    const CameraModel& camera_;
    const EmbreeScene& embree_;
    const Shader& shader_;
    mutable std::atomic<std::size_t> fallbacks_{0};
};

}  // namespace

Frame render(const Scene& scene, const Options& options, Timings* timings) {
    const int width = options.width > 0 ? options.width : scene.image.width;
    const int height = options.height > 0 ? options.height : scene.image.height;
    std::optional<tbb::global_control> limit;
    if (options.threads > 0)
        limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(options.threads));
    const FloatModeScope restore;
    setFlushToZero();

    Clock::time_point start = Clock::now();
    const CameraModel camera = makeCameraModel(scene.camera, width, height);
    EmbreeScene embree(scene, options.render.shading == Shading::Exact, options.threads);
    Shader shader(scene, options, camera);
    if (timings) timings->sceneBuildSeconds = secondsSince(start);

    Frame frame(width, height);
    if (options.aovs) frame.allocateAovs();
    std::atomic<std::size_t> aovPixels{0};
    start = Clock::now();
    const std::vector<glm::vec2> pattern = options.samplePositions.empty()
                                               ? samplePattern(std::max(1, options.render.spp))
                                               : options.samplePositions;
    const bool centreInPattern = pattern.size() == 1 && pattern[0] == glm::vec2(0.5f);
    Tracer tracer(scene, options, camera, embree, shader);

    constexpr int kTile = 16;
    const int tilesX = (width + kTile - 1) / kTile, tilesY = (height + kTile - 1) / kTile;
    const int tileCount = tilesX * tilesY;
    std::atomic<int> done{0};
    std::mutex progressMutex;
    tbb::parallel_for(
        tbb::blocked_range<int>(0, tileCount, 1), [&](const tbb::blocked_range<int>& r) {
            setFlushToZero();
            // Written by trace16 before they are read; made once per range of tiles.
            Sample samples[16], extra[16];
            const Sample* centre = centreInPattern ? samples : extra;
            // Counted here and added once: an atomic add per block from every
            // thread would pass its cache line between the cores.
            std::size_t rangeAovPixels = 0;
            for (int tile = r.begin(); tile != r.end(); ++tile) {
                const int x0 = (tile % tilesX) * kTile, y0 = (tile / tilesX) * kTile;
                const int x1 = std::min(x0 + kTile, width), y1 = std::min(y0 + kTile, height);
                for (int by = y0; by < y1; by += 4) {
                    for (int bx = x0; bx < x1; bx += 4) {
                        // A 4x4 pixel block (clipped at the image edge) as packets of
                        // 16 rays, one packet per sample position.
                        int count = 0;
                        glm::ivec2 pixels[16];
                        for (int y = by; y < std::min(by + 4, y1); ++y)
                            for (int x = bx; x < std::min(bx + 4, x1); ++x)
                                pixels[count++] = {x, y};
                        glm::vec3 sum[16] = {};
                        glm::vec2 at[16];
                        for (std::size_t k = 0; k < pattern.size(); ++k) {
                            for (int i = 0; i < count; ++i)
                                at[i] = glm::vec2(pixels[i]) + pattern[k];
                            tracer.trace16(at, count, samples);
                            // Box filter: the plain mean of the samples, in pattern order.
                            for (int i = 0; i < count; ++i) sum[i] += samples[i].colour;
                        }
                        // The AOVs: the one sample when it is the centre, else a ray of their own.
                        if (!options.aovs) {
                            for (int i = 0; i < count; ++i)
                                frame.rgba[frame.index(pixels[i].x, pixels[i].y)] =
                                    glm::vec4(sum[i] / float(pattern.size()), 1.0f);
                            continue;
                        }
                        rangeAovPixels += std::size_t(count);
                        if (!centreInPattern) {
                            for (int i = 0; i < count; ++i) at[i] = glm::vec2(pixels[i]) + 0.5f;
                            tracer.trace16(at, count, extra);
                        }
                        for (int i = 0; i < count; ++i) {
                            const std::size_t p = frame.index(pixels[i].x, pixels[i].y);
                            frame.rgba[p] = glm::vec4(sum[i] / float(pattern.size()), 1.0f);
                            frame.depth[p] = centre[i].depth;
                            frame.normal[p] = centre[i].normal;
                            frame.objectId[p] = centre[i].objectId;
                            frame.primitiveId[p] = centre[i].primitiveId;
                        }
                    }
                }
                int finished = ++done;
                if (options.progress) {
                    std::lock_guard<std::mutex> lock(progressMutex);
                    options.progress(double(finished) / double(tileCount));
                }
            }
            aovPixels += rangeAovPixels;
        });
    embree.check("tracing rays");
    if (timings) {
        timings->renderSeconds = secondsSince(start);
        timings->rays = std::size_t(width) * height *
                        (pattern.size() + (centreInPattern || !options.aovs ? 0 : 1));
        timings->aovPixels = aovPixels;
        timings->exactFallbacks = tracer.fallbacks();
    }
    return frame;
}

}  // namespace shadediff::raytrace
