// Which pinhole faces a camera renders: a camera whose rays stay within 60° of its axis gets one
// off-centre face, the tangent-plane bounding box of its image border; a wider one gets cube faces
// around its optical axis — the front face, the four side faces cropped by asymmetric frusta to the
// angles the lens reaches in any direction, the image corners included (+2° for sub-rays at the
// border), and the back face when it reaches
// beyond 125.26° (atan2(√2, −1), where the side faces end). Every face has a 2-pixel guard band and
// f = pixels per radian of the camera at its centre × supersample pixels per unit tangent.
// Pure geometry (no GL): the renderer draws the faces, the resampler looks rays up in them.
#pragma once

#include <vector>

#include "spherebench/core/camera/camera.h"
#include "spherebench/render/face_renderer.h"

namespace sb::sim {

std::vector<FaceSpec> plan_faces(const Camera& camera, int supersample);

// The face and tangent-plane pixel (column, row within the face) a camera-frame direction falls
// on: of the faces whose rectangle holds it, the one it is most nearly straight ahead of; −1 when
// none holds it.
int locate_on_faces(const std::vector<FaceSpec>& faces, const Vec3& direction_cam, Vec2* face_px = nullptr,
                    double* range_per_z = nullptr);

}  // namespace sb::sim
