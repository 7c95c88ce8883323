// The default "studio rig" used when a scene names no lights: a large warm soft key, a cooler weaker fill
// and a rim light (rectangular area lights, invisible to the camera), a dim constant environment and a
// grey cyclorama backdrop, framed for a ~0.2 m hand at the origin seen from (0, 0.12, 0.45).
// Also turns area-light descriptions into emissive quad meshes so they are sampled as area lights.
#pragma once

#include "render/environment.h"
#include "render/light_desc.h"
#include "render/scene_geometry.h"

#include <vector>

namespace gt::render {

struct StudioRig {
  std::vector<AreaLightDesc> areas;
  EnvironmentDesc environment;
  bool cyclorama = true;
};

StudioRig default_studio_rig();

// Appends an emissive quad mesh, its material and a static instance; returns the instance index.
int append_area_light(SceneGeometry& g, const AreaLightDesc& light);
// Appends the grey cyclorama (floor curving into a back wall behind the origin); returns the instance index.
int append_cyclorama(SceneGeometry& g);

}  // namespace gt::render
