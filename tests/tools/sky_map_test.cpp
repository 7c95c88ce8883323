// models/sky-sun.exr (tools/make_sky defaults): the sun disc delivers the stated irradiance from the
// stated direction, in the renderer's lat-long convention (render/environment.h).
#include "common/math.h"

#include <Imath/ImathVec.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

namespace {

TEST(SkyMap, SunIrradianceAndDirectionAsGenerated) {
  const std::string path = std::string(GT_SOURCE_DIR) + "/models/sky-sun.exr";
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in) << path;
  const int w = in->spec().width, h = in->spec().height;
  ASSERT_EQ(w, 2 * h);
  std::vector<float> px(static_cast<size_t>(w) * h * 3);
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, px.data()));

  // make_sky defaults: elevation 35 deg, azimuth 140 deg from -Z toward +X, radius 1 deg, irradiance 6.
  const double el = 35 * gt::kDegToRad, az = 140 * gt::kDegToRad;
  const Imath::V3d sun(std::cos(el) * std::sin(az), std::sin(el), -std::cos(el) * std::cos(az));
  Imath::V3d irradiance(0, 0, 0), centroid(0, 0, 0);
  double sky_max = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double u = (x + 0.5) / w, v = (y + 0.5) / h;
      const double phi = (u - 0.5) * 2 * gt::kPi, theta = v * gt::kPi;
      const Imath::V3d d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
      const double texel_sr = (2 * gt::kPi / w) * (gt::kPi / h) * std::sin(theta);
      const float* p = &px[(static_cast<size_t>(y) * w + x) * 3];
      if (d.dot(sun) > std::cos(1.5 * gt::kDegToRad)) {  // the disc and its texel fringe
        irradiance += Imath::V3d(p[0], p[1], p[2]) * (texel_sr * d.dot(sun));
        centroid += d * (p[0] * texel_sr);
      } else if (d.dot(sun) < std::cos(10 * gt::kDegToRad)) {
        sky_max = std::max(sky_max, static_cast<double>(p[0]));
      }
    }
  // The disc is a few texels wide, so its texel-centre discretisation costs a few percent of its power.
  EXPECT_NEAR(irradiance.x, 6.0 * 1.0, 6.0 * 0.06);
  EXPECT_NEAR(irradiance.y / irradiance.x, 0.95, 0.01);
  EXPECT_NEAR(irradiance.z / irradiance.x, 0.88, 0.01);
  EXPECT_GT(centroid.normalized().dot(sun), std::cos(0.3 * gt::kDegToRad));
  // Away from the sun the sky is ordinary sky: no texel brighter than a few units.
  EXPECT_LT(sky_max, 3.0);
  EXPECT_GT(sky_max, 0.5);
}

}  // namespace
