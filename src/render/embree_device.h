// Owning wrappers for Embree 3 handles (device, scene, geometry), in the style of Embree's minimal.cpp:
// the error callback is installed before anything else, and every handle is released by its owner.
// Errors reported by Embree become std::runtime_error at the next check() (the callback cannot throw).
#pragma once

#include <embree3/rtcore.h>

#include <atomic>
#include <string>

namespace gt::render {

class EmbreeDevice {
 public:
  // config: Embree device configuration string ("" = defaults; threads follow TBB's arena).
  explicit EmbreeDevice(const std::string& config = "");
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  RTCDevice get() const { return device_; }
  // Throws std::runtime_error with the first error message Embree reported since the last check.
  void check(const char* during) const;

 private:
  static void on_error(void* self, RTCError code, const char* message);
  RTCDevice device_ = nullptr;
  mutable std::atomic<bool> failed_{false};
  mutable std::string first_error_;
};

class EmbreeScene {
 public:
  EmbreeScene() = default;
  explicit EmbreeScene(RTCScene s) : scene_(s) {}
  ~EmbreeScene() { reset(); }
  EmbreeScene(EmbreeScene&& o) noexcept : scene_(o.scene_) { o.scene_ = nullptr; }
  EmbreeScene& operator=(EmbreeScene&& o) noexcept {
    if (this != &o) {
      reset();
      scene_ = o.scene_;
      o.scene_ = nullptr;
    }
    return *this;
  }
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;
  RTCScene get() const { return scene_; }
  void reset() {
    if (scene_) rtcReleaseScene(scene_);
    scene_ = nullptr;
  }

 private:
  RTCScene scene_ = nullptr;
};

class EmbreeGeometry {
 public:
  EmbreeGeometry() = default;
  explicit EmbreeGeometry(RTCGeometry g) : geom_(g) {}
  ~EmbreeGeometry() { reset(); }
  EmbreeGeometry(EmbreeGeometry&& o) noexcept : geom_(o.geom_) { o.geom_ = nullptr; }
  EmbreeGeometry& operator=(EmbreeGeometry&& o) noexcept {
    if (this != &o) {
      reset();
      geom_ = o.geom_;
      o.geom_ = nullptr;
    }
    return *this;
  }
  EmbreeGeometry(const EmbreeGeometry&) = delete;
  EmbreeGeometry& operator=(const EmbreeGeometry&) = delete;
  RTCGeometry get() const { return geom_; }
  void reset() {
    if (geom_) rtcReleaseGeometry(geom_);
    geom_ = nullptr;
  }

 private:
  RTCGeometry geom_ = nullptr;
};

}  // namespace gt::render
