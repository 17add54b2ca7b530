#include "src/scene/framing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace shadediff {
namespace {

constexpr double kPi = 3.14159265358979323846;

double radians(double degrees) { return degrees * kPi / 180.0; }

// normalize(), repeated until normalising again changes nothing (at most a
// few times): the loader normalises every light direction it reads.
glm::vec3 stableNormalize(glm::dvec3 v) {
    glm::vec3 d = glm::vec3(glm::normalize(v));
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 again = glm::normalize(d);
        if (again == d) break;
        d = again;
    }
    return d;
}

// A direction `azimuth` degrees from `front` towards `right` and `elevation`
// degrees towards `up` (all three orthonormal).
glm::dvec3 direction(glm::dvec3 front, glm::dvec3 right, glm::dvec3 up, double azimuthDeg,
                     double elevationDeg) {
    const double az = radians(azimuthDeg), el = radians(elevationDeg);
    return std::cos(el) * (std::cos(az) * front + std::sin(az) * right) + std::sin(el) * up;
}

}  // namespace

BoundingSphere boundingSphere(const std::vector<const Mesh*>& meshes) {
    Bounds box;
    for (const Mesh* m : meshes)
        for (const glm::vec3& p : m->positions) box.add(p);
    BoundingSphere s;
    if (box.empty()) return s;  // the unit sphere at the origin
    const glm::dvec3 c = (glm::dvec3(box.min) + glm::dvec3(box.max)) * 0.5;
    double r2 = 0.0;
    for (const Mesh* m : meshes)
        for (const glm::vec3& p : m->positions) {
            const glm::dvec3 d = glm::dvec3(p) - c;
            r2 = std::max(r2, glm::dot(d, d));
        }
    s.center = glm::vec3(c);
    s.exactRadius = std::sqrt(r2);
    s.extent = std::max({double(box.max.x) - box.min.x, double(box.max.y) - box.min.y,
                         double(box.max.z) - box.min.z});
    // The float centre is off the exact one by a rounding: a radius that
    // large more, rounded up, still encloses every vertex.
    double radius = (s.exactRadius + glm::length(glm::dvec3(s.center) - c)) * (1.0 + 1e-6);
    radius = std::max(radius, 1e-6 * glm::length(c));
    if (radius == 0.0) radius = 1e-6;  // one point at the origin
    s.radius = float(radius);          // inf past float's range: framingProblem says so
    return s;
}

std::string framingProblem(const BoundingSphere& sphere) {
    char text[320];
    if (!(sphere.exactRadius <= kMaxFramedRadius)) {
        std::snprintf(text, sizeof text,
                      "model too large to frame (extent %.3g world units, bounding radius %.3g; "
                      "the framed view and its lights are computed in float, which holds radii "
                      "up to %.0e): scale the object down (\"transform\": {\"scale\": ...})",
                      sphere.extent, sphere.exactRadius, kMaxFramedRadius);
        return text;
    }
    return {};
}

std::string framingWarning(const BoundingSphere& sphere) {
    if (!(sphere.exactRadius > 0.0 && sphere.exactRadius < kDimFramedRadius)) return {};
    char text[320];
    std::snprintf(text, sizeof text,
                  "a tiny model (extent %.3g world units, bounding radius %.3g): it is framed, but "
                  "below %.0e the light rig is closer to it than the shading model's attenuation "
                  "floor allows, so it renders darker than at unit scale; scale the object up "
                  "(\"transform\": {\"scale\": ...})",
                  sphere.extent, sphere.exactRadius, kDimFramedRadius);
    return text;
}

Camera frameCamera(const BoundingSphere& sphere, glm::vec3 up, float fovYDeg, float aspect) {
    const glm::dvec3 u = glm::normalize(glm::dvec3(up));
    glm::dvec3 front = glm::dvec3(0.0, 0.0, 1.0);
    if (std::fabs(glm::dot(front, u)) > 0.9) front = glm::dvec3(0.0, u.z > 0.0 ? -1.0 : 1.0, 0.0);
    front = glm::normalize(front - glm::dot(front, u) * u);
    const glm::dvec3 right = glm::cross(u, front);
    const glm::dvec3 eyeDir = direction(front, right, u, kFrameAzimuthDeg, kFrameElevationDeg);

    const double tanHalf = std::tan(radians(fovYDeg) * 0.5);
    const double limit = tanHalf * std::min(1.0, double(aspect));
    const double silhouette = std::atan((1.0 - kFrameMargin) * limit);  // angular radius
    const double r = sphere.radius;
    const double distance = r / std::sin(silhouette);

    Camera c;
    c.target = sphere.center;
    c.position = glm::vec3(glm::dvec3(sphere.center) + distance * eyeDir);
    c.up = up;
    c.fovYDeg = fovYDeg;
    c.near = float(std::max(distance - kFrameDepthPadding * r, 0.01 * r));
    c.far = float(distance + kFrameDepthPadding * r);
    return c;
}

std::vector<Light> lightRig(const BoundingSphere& sphere, const Camera& camera) {
    const glm::dvec3 c = sphere.center;
    const double r = sphere.radius;
    const glm::dvec3 forward =
        glm::normalize(glm::dvec3(camera.target) - glm::dvec3(camera.position));
    const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(camera.up)));
    const glm::dvec3 up = glm::cross(right, forward);
    const glm::dvec3 eye = -forward;
    const double distance = 4.0 * r;
    const float r2 = float(r * r);

    std::vector<Light> rig;
    Light key;
    key.type = LightType::Point;
    key.position = glm::vec3(c + distance * direction(eye, right, up, -45.0, 35.0));
    key.diffuse = key.specular = glm::vec3(7.0f * r2);
    rig.push_back(key);

    Light fill;
    fill.type = LightType::Directional;
    fill.direction = stableNormalize(-direction(eye, right, up, 60.0, -10.0));
    fill.diffuse = glm::vec3(0.25f);
    fill.specular = glm::vec3(0.0f);
    rig.push_back(fill);

    Light rim;
    rim.type = LightType::Spot;
    const glm::dvec3 toRim = direction(-eye, right, up, 0.0, 45.0);
    rim.position = glm::vec3(c + distance * toRim);
    rim.direction = stableNormalize(-toRim);
    rim.cutoffDeg = 20.0f;
    rim.falloff = SpotFalloff::Smoothstep;
    rim.innerDeg = 15.0f;
    rim.diffuse = rim.specular = glm::vec3(10.0f * r2);
    rig.push_back(rim);
    return rig;
}

}  // namespace shadediff
