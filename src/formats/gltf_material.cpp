// glTF materials and textures (formats/gltf_material.h). Every factor is range-checked; an image without
// decoded pixels or with an unsupported layout is an InputError naming "/images/i".
#include "formats/gltf_material.h"

#include "common/input_error.h"
#include "formats/gltf_accessor.h"
#include "render/material.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

namespace gt::formats {

namespace {

bool finite(double v) { return std::isfinite(v); }

std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

class MaterialReader {
 public:
  MaterialReader(const tinygltf::Model& model, const std::string& path, render::SceneGeometry& geo)
      : model_(model), path_(path), geo_(geo) {}

  int texture(int tex_index, bool srgb, const std::string& where, int tex_coord) {
    if (tex_index < 0) return -1;
    if (tex_index >= static_cast<int>(model_.textures.size()))
      throw InputError(path_, where + "/index", "texture " + std::to_string(tex_index) + " does not exist");
    if (tex_coord != 0) gltf_warning(path_, where + "/texCoord", "only TEXCOORD_0 is supported; using it");
    const tinygltf::Texture& t = model_.textures[tex_index];
    if (t.sampler >= 0 && t.sampler < static_cast<int>(model_.samplers.size())) {
      const tinygltf::Sampler& smp = model_.samplers[t.sampler];
      if (smp.wrapS != TINYGLTF_TEXTURE_WRAP_REPEAT || smp.wrapT != TINYGLTF_TEXTURE_WRAP_REPEAT)
        gltf_warning(path_, gltf_pointer("samplers", t.sampler), "only REPEAT wrapping is supported; using it");
    }
    const int src = t.source;
    if (src < 0 || src >= static_cast<int>(model_.images.size()))
      throw InputError(path_, gltf_pointer("textures", tex_index) + "/source",
                       "no usable image source (image " + std::to_string(src) + ")");
    const auto key = std::make_pair(src, srgb);
    if (auto it = texture_of_image_.find(key); it != texture_of_image_.end()) return it->second;
    const tinygltf::Image& img = model_.images[src];
    const std::string iw = gltf_pointer("images", src);
    if (img.image.empty() || img.width <= 0 || img.height <= 0)
      throw InputError(path_, iw, "image '" + img.uri + "' has no decoded pixels (missing file or undecodable data)");
    if (img.component < 1 || img.component > 4 || (img.bits != 8 && img.bits != 16))
      throw InputError(path_, iw,
                       "unsupported pixel layout: " + std::to_string(img.component) + " channels, " +
                           std::to_string(img.bits) + " bits");
    try {
      geo_.textures.push_back(render::texture_from_pixels(img.width, img.height, img.component, img.bits,
                                                          img.image.data(), img.image.size(), srgb));
    } catch (const std::invalid_argument& e) {
      throw InputError(path_, iw, e.what());
    }
    const int id = static_cast<int>(geo_.textures.size()) - 1;
    texture_of_image_[key] = id;
    return id;
  }

  render::Material material(int i) {
    const tinygltf::Material& m = model_.materials[i];
    const std::string w = gltf_pointer("materials", i);
    render::Material out;
    out.name = m.name;
    const auto& pbr = m.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() != 4)
      throw InputError(path_, w + "/pbrMetallicRoughness/baseColorFactor", "expected 4 numbers");
    for (int c = 0; c < 4; ++c) {
      const double v = pbr.baseColorFactor[c];
      if (!finite(v) || v < 0.0 || v > 1.0)
        throw InputError(path_, w + "/pbrMetallicRoughness/baseColorFactor/" + std::to_string(c),
                         "expected a number in [0, 1]");
      out.base_color_factor[c] = static_cast<float>(v);
    }
    const auto unit = [&](double v, const std::string& field) {
      if (!finite(v) || v < 0.0 || v > 1.0) throw InputError(path_, w + field, "expected a number in [0, 1]");
      return static_cast<float>(v);
    };
    out.metallic_factor = unit(pbr.metallicFactor, "/pbrMetallicRoughness/metallicFactor");
    out.roughness_factor = unit(pbr.roughnessFactor, "/pbrMetallicRoughness/roughnessFactor");
    out.base_color_texture = texture(pbr.baseColorTexture.index, true, w + "/pbrMetallicRoughness/baseColorTexture",
                                     pbr.baseColorTexture.texCoord);
    out.metallic_roughness_texture =
        texture(pbr.metallicRoughnessTexture.index, false, w + "/pbrMetallicRoughness/metallicRoughnessTexture",
                pbr.metallicRoughnessTexture.texCoord);
    out.normal_texture = texture(m.normalTexture.index, false, w + "/normalTexture", m.normalTexture.texCoord);
    if (!finite(m.normalTexture.scale)) throw InputError(path_, w + "/normalTexture/scale", "not finite");
    out.normal_scale = static_cast<float>(m.normalTexture.scale);
    if (m.emissiveFactor.size() != 3) throw InputError(path_, w + "/emissiveFactor", "expected 3 numbers");
    for (int c = 0; c < 3; ++c) {
      const double v = m.emissiveFactor[c];
      if (!finite(v) || v < 0.0)
        throw InputError(path_, w + "/emissiveFactor/" + std::to_string(c), "expected a number >= 0");
      out.emissive_factor[c] = static_cast<float>(v);
    }
    out.emissive_texture = texture(m.emissiveTexture.index, true, w + "/emissiveTexture", m.emissiveTexture.texCoord);
    if (auto it = m.extensions.find("KHR_materials_emissive_strength"); it != m.extensions.end()) {
      const std::string ew = w + "/extensions/KHR_materials_emissive_strength/emissiveStrength";
      if (it->second.Has("emissiveStrength")) {
        const tinygltf::Value& s = it->second.Get("emissiveStrength");
        if (!s.IsNumber() || !finite(s.GetNumberAsDouble()) || s.GetNumberAsDouble() < 0.0)
          throw InputError(path_, ew, "expected a number >= 0");
        out.emissive_strength = static_cast<float>(s.GetNumberAsDouble());
      }
    }
    if (auto it = m.extensions.find("KHR_materials_specular"); it != m.extensions.end()) {
      const std::string sw = w + "/extensions/KHR_materials_specular/specularFactor";
      if (it->second.Has("specularFactor")) {
        const tinygltf::Value& s = it->second.Get("specularFactor");
        if (!s.IsNumber() || !finite(s.GetNumberAsDouble()) || s.GetNumberAsDouble() < 0.0 ||
            s.GetNumberAsDouble() > 1.0)
          throw InputError(path_, sw, "expected a number in 0 .. 1");
        out.specular_factor = static_cast<float>(s.GetNumberAsDouble());
      }
    }
    read_subsurface(m, w, out);
    out.double_sided = m.doubleSided;
    return out;
  }

  // Random-walk subsurface scattering (render/subsurface.h), from either
  //   "extras": {"subsurface": {"radius_mm": [r, g, b], "ior": 1.4}} (albedo: the base colour), or
  //   KHR_materials_diffuse_transmission (diffuseTransmissionFactor > 0) with KHR_materials_volume: the
  //   mean free path per channel is attenuationDistance x attenuationColor (metres), the coat's index
  //   KHR_materials_ior's (default 1.4, skin).
  void read_subsurface(const tinygltf::Material& m, const std::string& w, render::Material& out) {
    const auto number = [&](const tinygltf::Value& v, const std::string& field, double lo, double hi) {
      if (!v.IsNumber() || !finite(v.GetNumberAsDouble()) || v.GetNumberAsDouble() < lo || v.GetNumberAsDouble() > hi)
        throw InputError(path_, field, "expected a number in " + short_number(lo) + " .. " + short_number(hi));
      return static_cast<float>(v.GetNumberAsDouble());
    };
    const auto triple = [&](const tinygltf::Value& v, const std::string& field, double lo, double hi) {
      if (!v.IsArray() || v.ArrayLen() != 3) throw InputError(path_, field, "expected 3 numbers");
      Imath::V3f r;
      for (int c = 0; c < 3; ++c) r[c] = number(v.Get(c), field + "/" + std::to_string(c), lo, hi);
      return r;
    };
    float ior = 1.4f;
    if (auto it = m.extensions.find("KHR_materials_ior"); it != m.extensions.end() && it->second.Has("ior"))
      ior = number(it->second.Get("ior"), w + "/extensions/KHR_materials_ior/ior", 1.0, 3.0);
    if (m.extras.IsObject() && m.extras.Has("subsurface")) {
      const std::string ew = w + "/extras/subsurface";
      const tinygltf::Value& e = m.extras.Get("subsurface");
      if (!e.IsObject() || !e.Has("radius_mm"))
        throw InputError(path_, ew, "expected {\"radius_mm\": [r, g, b], \"ior\": 1.4}");
      out.subsurface.enabled = true;
      out.subsurface.radius = triple(e.Get("radius_mm"), ew + "/radius_mm", 1e-6, 1000.0) * 1e-3f;
      out.subsurface.ior = e.Has("ior") ? number(e.Get("ior"), ew + "/ior", 1.0, 3.0) : ior;
      return;
    }
    const auto dt = m.extensions.find("KHR_materials_diffuse_transmission");
    const auto vol = m.extensions.find("KHR_materials_volume");
    if (dt == m.extensions.end() || vol == m.extensions.end()) return;
    const std::string dw = w + "/extensions/KHR_materials_diffuse_transmission/diffuseTransmissionFactor";
    const float factor = dt->second.Has("diffuseTransmissionFactor")
                             ? number(dt->second.Get("diffuseTransmissionFactor"), dw, 0.0, 1.0)
                             : 0.0f;
    if (!(factor > 0.0f)) return;
    const std::string vw = w + "/extensions/KHR_materials_volume";
    if (!vol->second.Has("attenuationDistance")) return;  // infinite: no medium to walk in
    const float distance = number(vol->second.Get("attenuationDistance"), vw + "/attenuationDistance", 1e-9, 1e6);
    Imath::V3f color(1, 1, 1);
    if (vol->second.Has("attenuationColor"))
      color = triple(vol->second.Get("attenuationColor"), vw + "/attenuationColor", 0.0, 1.0);
    out.subsurface.enabled = true;
    out.subsurface.radius = color * distance;
    out.subsurface.ior = ior;
  }

 private:
  const tinygltf::Model& model_;
  const std::string& path_;
  render::SceneGeometry& geo_;
  std::map<std::pair<int, bool>, int> texture_of_image_;  // (image, srgb) -> render texture
};

}  // namespace

void read_gltf_materials(const tinygltf::Model& model, const std::string& path, render::SceneGeometry& geometry) {
  MaterialReader reader(model, path, geometry);
  for (size_t i = 0; i < model.materials.size(); ++i)
    geometry.materials.push_back(reader.material(static_cast<int>(i)));
}

}  // namespace gt::formats
