// Embree device ownership and error reporting (Embree 3 API, rtcSetDeviceErrorFunction first, as in
// Embree's minimal.cpp tutorial).
#include "render/embree_device.h"

#include <mutex>
#include <stdexcept>

namespace gt::render {

namespace {
std::mutex g_error_mutex;
}

EmbreeDevice::EmbreeDevice(const std::string& config) {
  device_ = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (!device_) {
    throw std::runtime_error("Embree: cannot create device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  }
  rtcSetDeviceErrorFunction(device_, &EmbreeDevice::on_error, this);
}

EmbreeDevice::~EmbreeDevice() {
  if (device_) rtcReleaseDevice(device_);
}

void EmbreeDevice::on_error(void* self, RTCError code, const char* message) {
  auto* d = static_cast<EmbreeDevice*>(self);
  std::lock_guard<std::mutex> lock(g_error_mutex);
  if (!d->failed_.load()) {
    d->first_error_ = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : "");
    d->failed_.store(true);
  }
}

void EmbreeDevice::check(const char* during) const {
  if (!failed_.load()) return;
  std::lock_guard<std::mutex> lock(g_error_mutex);
  const std::string msg = std::string(during) + ": " + first_error_;
  failed_.store(false);
  first_error_.clear();
  throw std::runtime_error(msg);
}

}  // namespace gt::render
