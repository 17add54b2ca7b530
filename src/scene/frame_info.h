// FrameInfo (frame.h) filled from the scene a frame was rendered from, for
// writeFrame's EXR attributes and Cryptomatte layers.
#pragma once

#include <string>

#include "src/image/frame.h"
#include "src/scene/scene.h"

namespace shadediff {

// Everything FrameInfo holds, for `frame` rendered from `scene` with
// `settings` by `renderer` ("raytrace" or "raster"): the renderer, mode,
// reflection, scene name and fingerprint, the camera matrices (from
// makeCameraModel at the frame's size), the object and material names, and
// each pixel's material (from its object and primitive ids: a primitive's
// one material, a mesh triangle's own; kNoHit where nothing was hit or the
// ids are out of range).
FrameInfo describeFrame(const Scene& scene, const RenderSettings& settings,
                        const std::string& renderer, const Frame& frame);

// OpenEXR's worldToCamera and worldToNDC for a camera model (frame.h's
// FrameInfo says what they are): from gluLookAt's right-handed view space
// (-z forward) by negating z; from GL clip space by x' = (x + 1) / 2,
// y' = (1 - y) / 2, which puts the top-left image corner at (0, 0).
glm::mat4 exrCameraFromWorld(const glm::mat4& viewFromWorld);
glm::mat4 exrNdcFromWorld(const glm::mat4& clipFromWorld);

}  // namespace shadediff
