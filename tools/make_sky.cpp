// make_sky: a reproducible HDR sky for lighting tests and the `hdri` benchmark preset: a lat-long
// (equirectangular) EXR in gesturetrace's environment convention (render/environment.h: the map's centre
// looks along -Z, the top row straight up) with a blue-to-white sky gradient, a darker ground below the
// horizon and a small, very bright sun disc with a soft aureole. No randomness and no timestamps, so the
// same arguments give the same bytes.
//   make_sky -o models/sky-sun.exr [--width 1024] [--sun-elevation-deg 35] [--sun-azimuth-deg 140]
//            [--sun-radius-deg 1.0] [--sun-irradiance 6] [--sky-zenith R,G,B] [--sky-horizon R,G,B]
#include "common/math.h"

#include <CLI/CLI.hpp>
#include <Imath/ImathVec.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Imath::V3d;

V3d parse_rgb(const std::string& s) {
  V3d c;
  char comma;
  std::istringstream in(s);
  if (!(in >> c.x >> comma >> c.y >> comma >> c.z)) throw CLI::ValidationError("colour", "expected R,G,B: " + s);
  return c;
}

// Direction of texel centre (x, y) in the renderer's mapping: u = 0.5 + atan2(d.x, -d.z) / 2pi,
// v = acos(d.y) / pi.
V3d texel_direction(int x, int y, int w, int h) {
  const double u = (x + 0.5) / w, v = (y + 0.5) / h;
  const double phi = (u - 0.5) * 2 * gt::kPi, theta = v * gt::kPi;
  return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"make_sky: a reproducible lat-long HDR sky with a small bright sun (EXR)"};
  std::string out, zenith_s = "0.18,0.32,0.75", horizon_s = "0.85,0.88,0.95", ground_s = "0.12,0.11,0.10";
  int width = 1024;
  double sun_el = 35, sun_az = 140, sun_radius = 1.0, sun_irradiance = 6.0;
  app.add_option("-o,--output", out, "output EXR")->required();
  app.add_option("--width", width, "map width (height = width / 2)")->check(CLI::Range(16, 16384));
  app.add_option("--sun-elevation-deg", sun_el)->check(CLI::Range(-90.0, 90.0));
  app.add_option("--sun-azimuth-deg", sun_az, "degrees from -Z (the map centre) toward +X")
      ->check(CLI::Range(-360.0, 360.0));
  app.add_option("--sun-radius-deg", sun_radius, "angular radius of the disc")->check(CLI::Range(0.05, 20.0));
  app.add_option("--sun-irradiance", sun_irradiance,
                 "irradiance of the disc at normal incidence (W/m^2 in scene units)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--sky-zenith", zenith_s, "sky radiance straight up, R,G,B");
  app.add_option("--sky-horizon", horizon_s, "sky radiance at the horizon, R,G,B");
  app.add_option("--ground", ground_s, "radiance below the horizon, R,G,B");
  CLI11_PARSE(app, argc, argv);
  const V3d zenith = parse_rgb(zenith_s), horizon = parse_rgb(horizon_s), ground = parse_rgb(ground_s);

  const int height = width / 2;
  const double el = sun_el * gt::kDegToRad, az = sun_az * gt::kDegToRad;
  const V3d sun(std::cos(el) * std::sin(az), std::sin(el), -std::cos(el) * std::cos(az));
  const double cos_r = std::cos(sun_radius * gt::kDegToRad);
  const double disc_sr = 2 * gt::kPi * (1 - cos_r);
  const double sun_radiance = sun_irradiance / disc_sr;  // a uniform disc of this solid angle
  std::vector<float> px(static_cast<size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const V3d d = texel_direction(x, y, width, height);
      V3d c;
      if (d.y >= 0) {
        // Sky: horizon colour fading to the zenith's, brightest near the horizon (Rayleigh-like).
        const double t = std::pow(d.y, 0.6);
        c = horizon * (1 - t) + zenith * t;
      } else {
        // Ground, with a thin bright band just under the horizon (no hard seam).
        const double t = std::min(1.0, -d.y * 12);
        c = horizon * (1 - t) + ground * t;
      }
      const double cos_sun = d.dot(sun);
      if (cos_sun > cos_r) c += V3d(1.0, 0.95, 0.88) * sun_radiance;
      // Aureole: forward-scattered light around the disc, a few percent of the sun's power.
      const double angle = std::acos(std::clamp(cos_sun, -1.0, 1.0));
      c += V3d(1.0, 0.9, 0.75) * (0.8 * std::exp(-angle / (6 * gt::kDegToRad)));
      float* p = &px[(static_cast<size_t>(y) * width + x) * 3];
      p[0] = static_cast<float>(c.x), p[1] = static_cast<float>(c.y), p[2] = static_cast<float>(c.z);
    }
  auto file = OIIO::ImageOutput::create(out);
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::HALF);
  spec.attribute("compression", "zip");
  spec.attribute("Software", "gesturetrace make_sky");
  spec.attribute("DateTime", std::string());  // OIIO omits the wall-clock stamp: same arguments, same bytes
  if (!file || !file->open(out, spec) || !file->write_image(OIIO::TypeDesc::FLOAT, px.data()) || !file->close()) {
    std::fprintf(stderr, "make_sky: cannot write %s\n", out.c_str());
    return 1;
  }
  std::fprintf(stderr,
               "make_sky: %s: %dx%d, sun at elevation %.1f deg, azimuth %.1f deg, radius %.2f deg, radiance %.1f\n",
               out.c_str(), width, height, sun_el, sun_az, sun_radius, sun_radiance);
  return 0;
}
