// Light descriptions as the scene file gives them: rectangular area lights and the rig choice
// (KHR_lights_punctual lights use PunctualLight from scene_geometry.h). Plain data, no Embree.
#pragma once

#include "render/scene_geometry.h"

#include <Imath/ImathVec.h>

#include <string>
#include <vector>

namespace gt::render {

// A rectangular area light (becomes an emissive quad mesh). It faces look_at; size is width along the
// quad's right axis (facing x up) and height along its up axis.
struct AreaLightDesc {
  std::string name;
  Imath::V3f position{0, 0.5f, 0.5f};
  Imath::V3f look_at{0, 0, 0};
  Imath::V3f up{0, 1, 0};
  Imath::V2f size{0.5f, 0.5f};
  Imath::V3f color{1, 1, 1};
  float intensity = 1.0f;          // radiance scale, W / (sr m^2)
  bool visible_to_camera = false;  // seen in reflections and by indirect rays either way
  bool two_sided = false;
};

struct LightRig {
  bool use_studio_rig = true;   // the scene file named no "lights"
  bool studio_backdrop = true;  // with the studio rig: add its grey cyclorama (off if the scene has one)
  std::vector<PunctualLight> punctual;
  std::vector<AreaLightDesc> areas;
};

}  // namespace gt::render
