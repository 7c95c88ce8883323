// glTF accessor reading (formats/gltf_accessor.h): spec 3.6.2 (buffer views, strides, alignment), 3.6.2.3
// (accessors without a buffer view are zeros), 3.11 (normalized integer components).
#include "formats/gltf_accessor.h"

#include "common/input_error.h"

#include <algorithm>
#include <cstring>
#include <iostream>

namespace gt::formats {

namespace {

constexpr size_t kMaxAccessorCount = size_t(1) << 27;  // 134M elements: anything above is corrupt here

float component_as_float(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? p[0] / 255.0f : p[0];
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float f = static_cast<int8_t>(p[0]);
      return normalized ? std::max(f / 127.0f, -1.0f) : f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t u;
      std::memcpy(&u, p, 2);
      return normalized ? u / 65535.0f : u;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t s;
      std::memcpy(&s, p, 2);
      return normalized ? std::max(s / 32767.0f, -1.0f) : s;
    }
    default:
      return 0.0f;
  }
}

}  // namespace

std::string gltf_pointer(const char* section, size_t i) { return std::string("/") + section + "/" + std::to_string(i); }

void gltf_warning(const std::string& path, const std::string& where, const std::string& what) {
  std::cerr << "warning: " << path << ": " << where << ": " << what << "\n";
}

ElementView view_accessor(const tinygltf::Model& model, const std::string& path, int index,
                          const std::string& used_as) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size()))
    throw InputError(path, used_as,
                     "accessor index " + std::to_string(index) + " out of range (" +
                         std::to_string(model.accessors.size()) + " accessors)");
  const tinygltf::Accessor& a = model.accessors[index];
  const std::string where = gltf_pointer("accessors", index);
  if (a.sparse.isSparse) throw InputError(path, where, "sparse accessors are not supported");
  const int comp_size = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
  const int ncomp = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  if (comp_size <= 0)
    throw InputError(path, where + "/componentType", "unknown component type " + std::to_string(a.componentType));
  if (ncomp <= 0) throw InputError(path, where + "/type", "unknown accessor type");
  if (a.count == 0 || a.count > kMaxAccessorCount)
    throw InputError(path, where + "/count", "count " + std::to_string(a.count) + " is not in [1, 2^27]");
  ElementView v;
  v.count = a.count;
  v.components = ncomp;
  v.component_type = a.componentType;
  v.normalized = a.normalized;
  const size_t elem = static_cast<size_t>(comp_size) * ncomp;
  if (a.bufferView < 0) return v;  // zeros
  if (a.bufferView >= static_cast<int>(model.bufferViews.size()))
    throw InputError(path, where + "/bufferView", "buffer view " + std::to_string(a.bufferView) + " does not exist");
  const tinygltf::BufferView& bv = model.bufferViews[a.bufferView];
  const std::string bv_where = gltf_pointer("bufferViews", a.bufferView);
  if (bv.buffer < 0 || bv.buffer >= static_cast<int>(model.buffers.size()))
    throw InputError(path, bv_where + "/buffer", "buffer " + std::to_string(bv.buffer) + " does not exist");
  const tinygltf::Buffer& buf = model.buffers[bv.buffer];
  if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
    throw InputError(path, bv_where,
                     "byteOffset " + std::to_string(bv.byteOffset) + " + byteLength " + std::to_string(bv.byteLength) +
                         " exceeds buffer " + std::to_string(bv.buffer) + " of " + std::to_string(buf.data.size()) +
                         " bytes (truncated or missing buffer?)");
  const size_t stride = bv.byteStride ? bv.byteStride : elem;
  if (stride < elem || stride > 252 || stride % comp_size != 0)
    throw InputError(
        path, bv_where + "/byteStride",
        "byteStride " + std::to_string(stride) + " invalid for elements of " + std::to_string(elem) + " bytes");
  if (a.byteOffset % comp_size != 0)
    throw InputError(path, where + "/byteOffset", "not a multiple of the component size");
  // Last byte read: byteOffset + stride * (count - 1) + elem, all within the view.
  const size_t needed = a.byteOffset + stride * (a.count - 1) + elem;
  if (needed > bv.byteLength)
    throw InputError(path, where,
                     std::to_string(a.count) + " elements at stride " + std::to_string(stride) + " need " +
                         std::to_string(needed) + " bytes, buffer view " + std::to_string(a.bufferView) + " has " +
                         std::to_string(bv.byteLength));
  v.data = buf.data.data() + bv.byteOffset + a.byteOffset;
  v.stride = stride;
  return v;
}

std::vector<float> read_float_attribute(const tinygltf::Model& model, const std::string& path, int index,
                                        const std::string& used_as, int ncomp, bool allow_normalized) {
  const ElementView v = view_accessor(model, path, index, used_as);
  const std::string where = gltf_pointer("accessors", index);
  if (v.components != ncomp)
    throw InputError(path, where + "/type", "expected " + std::to_string(ncomp) + " components for " + used_as);
  const bool ok_type = v.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                       (allow_normalized && v.normalized &&
                        (v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                         v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT));
  if (!ok_type)
    throw InputError(path, where + "/componentType",
                     std::string("expected FLOAT") + (allow_normalized ? " or normalized UNSIGNED_BYTE/SHORT" : "") +
                         " for " + used_as);
  const int comp_size = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(v.component_type));
  std::vector<float> out(v.count * ncomp, 0.0f);
  if (!v.data) return out;
  for (size_t i = 0; i < v.count; ++i)
    for (int c = 0; c < ncomp; ++c) {
      const float f = component_as_float(v.data + i * v.stride + c * comp_size, v.component_type, v.normalized);
      if (!std::isfinite(f))
        throw InputError(path, where, "element " + std::to_string(i) + " is not finite (" + used_as + ")");
      out[i * ncomp + c] = f;
    }
  return out;
}

std::vector<uint32_t> read_indices(const tinygltf::Model& model, const std::string& path, int index,
                                   const std::string& used_as, size_t vertex_count) {
  const ElementView v = view_accessor(model, path, index, used_as);
  const std::string where = gltf_pointer("accessors", index);
  if (v.components != 1) throw InputError(path, where + "/type", "indices must be SCALAR");
  if (v.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      v.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      v.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    throw InputError(path, where + "/componentType", "indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
  std::vector<uint32_t> out(v.count, 0u);
  if (!v.data) return out;
  for (size_t i = 0; i < v.count; ++i) {
    const unsigned char* p = v.data + i * v.stride;
    uint32_t idx = 0;
    if (v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
      idx = p[0];
    } else if (v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
      uint16_t s;
      std::memcpy(&s, p, 2);
      idx = s;
    } else {
      std::memcpy(&idx, p, 4);
    }
    if (idx >= vertex_count)
      throw InputError(path, where,
                       "index " + std::to_string(idx) + " at element " + std::to_string(i) + " >= vertex count " +
                           std::to_string(vertex_count));
    out[i] = idx;
  }
  return out;
}

}  // namespace gt::formats
