#include "src/scene/frame_info.h"

#include <cstdio>

#include "src/scene/camera.h"

namespace shadediff {

glm::mat4 exrCameraFromWorld(const glm::mat4& viewFromWorld) {
    glm::mat4 flipZ(1.0f);
    flipZ[2][2] = -1.0f;
    return flipZ * viewFromWorld;
}

glm::mat4 exrNdcFromWorld(const glm::mat4& clipFromWorld) {
    // Before the w divide: x' = (x + w) / 2, y' = (w - y) / 2; z, w kept.
    glm::mat4 exrFromClip(1.0f);  // column-major: [column][row]
    exrFromClip[0][0] = 0.5f;     // x' from x
    exrFromClip[1][1] = -0.5f;    // y' from y
    exrFromClip[3][0] = 0.5f;     // x' from w
    exrFromClip[3][1] = 0.5f;     // y' from w
    return exrFromClip * clipFromWorld;
}

FrameInfo describeFrame(const Scene& scene, const RenderSettings& settings,
                        const std::string& renderer, const Frame& frame) {
    FrameInfo info;
    info.renderer = renderer;
    info.shading = toString(settings.shading);
    info.reflection = toString(settings.reflection);
    info.sceneName = scene.name;
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fingerprint(scene)));
    info.sceneFingerprint = hex;
    const CameraModel camera = makeCameraModel(scene.camera, frame.width, frame.height);
    info.hasCamera = true;
    info.cameraFromWorld = exrCameraFromWorld(camera.viewFromWorld);
    info.ndcFromWorld = exrNdcFromWorld(camera.clipFromWorld);
    for (const Object& o : scene.objects) info.objectNames.push_back(o.name);
    for (const Material& m : scene.materials) info.materialNames.push_back(m.name);
    if (frame.hasIds()) {
        info.materialId.assign(frame.pixelCount(), kNoHit);
        for (std::size_t i = 0; i < frame.pixelCount(); ++i) {
            const std::uint32_t o = frame.objectId[i], p = frame.primitiveId[i];
            if (o >= scene.objects.size()) continue;
            // A primitive has one material; its primitive ids in `exact` are
            // surface pieces, not triangles. A mesh's are its triangles.
            const Object& object = scene.objects[o];
            const std::vector<std::uint32_t>& materials = object.mesh.materials;
            if (object.type != ObjectType::Mesh && !materials.empty())
                info.materialId[i] = materials.front();
            else if (p < materials.size())
                info.materialId[i] = materials[p];
        }
    }
    return info;
}

}  // namespace shadediff
