// Statistical tests of the metallic-roughness BSDF (render/bsdf.h), after pbrt-v4's bsdfs_test.cpp:
// chi-square goodness of fit of sample() against pdf() (significance 0.01, Sidak-corrected), sample
// weights against an independent uniform-sphere integral of eval(), energy bounds and white-furnace
// albedos with and without Kulla-Conty compensation, and reciprocity of f.
#include "render/bsdf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace gt::render {
namespace {

using Imath::V3f;
constexpr double kPi = 3.14159265358979323846;

struct Config {
  V3f base;
  float metallic, roughness, theta_o_deg;
};

std::string describe(const Config& c) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "base (%.2f %.2f %.2f) metallic %.2f roughness %.2f theta_o %.0f deg", c.base.x,
                c.base.y, c.base.z, c.metallic, c.roughness, c.theta_o_deg);
  return buf;
}

V3f wo_of(float theta_deg) {
  const float t = static_cast<float>(theta_deg * kPi / 180.0);
  return V3f(std::sin(t), 0.0f, std::cos(t));
}

Bsdf make_bsdf(const Config& c, bool ms = true) {
  SurfaceSample s;
  s.base_color = c.base;
  s.metallic = c.metallic;
  s.roughness = c.roughness;
  s.shading_normal = V3f(0, 0, 1);
  s.geometric_normal = V3f(0, 0, 1);
  return Bsdf(s, wo_of(c.theta_o_deg), ms);
}

struct Rng {
  std::mt19937 gen;
  explicit Rng(uint32_t seed) : gen(seed) {}
  float next() { return static_cast<float>(gen() >> 8) * (1.0f / 16777216.0f); }
};

// ---- chi-square machinery -------------------------------------------------------------------------

// Regularised upper incomplete gamma Q(a, x) (series for x < a + 1, Lentz continued fraction otherwise).
double gamma_q(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double gln = std::lgamma(a);
  if (x < a + 1.0) {
    double ap = a, sum = 1.0 / a, del = sum;
    for (int n = 0; n < 10000; ++n) {
      ap += 1.0;
      del *= x / ap;
      sum += del;
      if (std::fabs(del) < std::fabs(sum) * 1e-15) break;
    }
    return 1.0 - sum * std::exp(-x + a * std::log(x) - gln);
  }
  double b = x + 1.0 - a, c = 1.0 / 1e-300, d = 1.0 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < 1e-300) d = 1e-300;
    c = b + an / c;
    if (std::fabs(c) < 1e-300) c = 1e-300;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-15) break;
  }
  return std::exp(-x + a * std::log(x) - gln) * h;
}

using Fn = std::function<double(double)>;

double simpson_rec(const Fn& f, double a, double b, double fa, double fm, double fb, double whole, double eps,
                   int depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm), right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  const double delta = left + right - whole;
  if (depth <= 0 || std::fabs(delta) <= 15.0 * eps) return left + right + delta / 15.0;
  return simpson_rec(f, a, m, fa, flm, fm, left, 0.5 * eps, depth - 1) +
         simpson_rec(f, m, b, fm, frm, fb, right, 0.5 * eps, depth - 1);
}

double adaptive_simpson(const Fn& f, double a, double b, double eps, int depth) {
  const double fa = f(a), fb = f(b), fm = f(0.5 * (a + b));
  return simpson_rec(f, a, b, fa, fm, fb, (b - a) / 6.0 * (fa + 4.0 * fm + fb), eps, depth);
}

// A partition of the sphere into nx * ny rectangles of a parametrisation (x, y) -> direction, with
// the solid-angle Jacobian; to_xy maps a direction back.
struct Binning {
  std::string name;
  int nx, ny;
  double x0, x1, y0, y1;
  std::function<V3f(double, double)> dir;
  std::function<double(double, double)> jacobian;
  std::function<void(const V3f&, double&, double&)> to_xy;
};

// Bins uniform in (cos theta, phi) around the normal (pbrt-v4's layout).
Binning cos_phi_binning() {
  Binning b{"cos-phi", 50, 100, -1.0, 1.0, 0.0, 2.0 * kPi, {}, {}, {}};
  b.dir = [](double x, double y) {
    const double s = std::sqrt(std::max(0.0, 1.0 - x * x));
    return V3f(float(s * std::cos(y)), float(s * std::sin(y)), float(x));
  };
  b.jacobian = [](double, double) { return 1.0; };
  b.to_xy = [](const V3f& w, double& x, double& y) {
    x = std::clamp(double(w.z), -1.0, 1.0);
    y = std::atan2(double(w.y), double(w.x));
    if (y < 0) y += 2.0 * kPi;
  };
  return b;
}

// Bins uniform in (log theta', phi') around the mirror direction: a near-mirror lobe is then smooth in
// every bin, so its bin integrals converge (uniform cos-theta bins cannot resolve a 0.3-degree peak).
Binning log_polar_binning(const V3f& pole) {
  const V3f z = pole.normalized();
  const V3f a = std::fabs(z.x) < 0.9f ? V3f(1, 0, 0) : V3f(0, 1, 0);
  const V3f x_axis = (a - z * z.dot(a)).normalized();
  const V3f y_axis = z.cross(x_axis);
  Binning b{"log-polar", 60, 60, std::log(1e-7), std::log(kPi), 0.0, 2.0 * kPi, {}, {}, {}};
  b.dir = [=](double x, double y) {
    const double t = std::exp(x);
    const double s = std::sin(t);
    return (float(s * std::cos(y)) * x_axis + float(s * std::sin(y)) * y_axis + float(std::cos(t)) * z).normalized();
  };
  b.jacobian = [](double x, double) {
    const double t = std::exp(x);
    return std::sin(t) * t;
  };
  b.to_xy = [=](const V3f& w, double& x, double& y) {
    const double cz = w.dot(z), cx = w.dot(x_axis), cy = w.dot(y_axis);
    const double t = std::atan2(std::sqrt(cx * cx + cy * cy), cz);
    x = std::log(std::max(t, 1e-7));
    y = std::atan2(cy, cx);
    if (y < 0) y += 2.0 * kPi;
  };
  return b;
}

struct ChiSquareResult {
  double p_value;
  int dof;
  bool sampled_where_pdf_zero;
  double mass;  // integral of pdf over the sphere
};

// one_point: sample with Bsdf::sample(V2f) (the lobe choice rescaled and reused), as the integrator does.
ChiSquareResult chi_square(const Bsdf& bsdf, const Binning& bin, int samples, uint32_t seed, bool one_point = false) {
  const int n = bin.nx * bin.ny;
  std::vector<double> observed(n, 0.0), expected(n, 0.0);
  const double dx = (bin.x1 - bin.x0) / bin.nx, dy = (bin.y1 - bin.y0) / bin.ny;
  Rng rng(seed);
  for (int i = 0; i < samples; ++i) {
    const float ul = rng.next();
    const Imath::V2f u(rng.next(), rng.next());
    BsdfSample s;
    if (!(one_point ? bsdf.sample(Imath::V2f(ul, u.y), s) : bsdf.sample(ul, u, s))) continue;
    double x, y;
    bin.to_xy(s.wi, x, y);
    const int ix = std::clamp(int((x - bin.x0) / dx), 0, bin.nx - 1);
    const int iy = std::clamp(int((y - bin.y0) / dy), 0, bin.ny - 1);
    observed[ix * bin.ny + iy] += 1.0;
  }
  double mass = 0.0;
  for (int ix = 0; ix < bin.nx; ++ix) {
    const double xa = bin.x0 + ix * dx, xb = xa + dx;
    for (int iy = 0; iy < bin.ny; ++iy) {
      const double ya = bin.y0 + iy * dy, yb = ya + dy;
      const Fn inner_of_x = [&](double x) {
        const Fn g = [&](double y) { return double(bsdf.pdf(bin.dir(x, y))) * bin.jacobian(x, y); };
        return adaptive_simpson(g, ya, yb, 1e-7, 8);
      };
      const double v = adaptive_simpson(inner_of_x, xa, xb, 1e-7, 8);
      expected[ix * bin.ny + iy] = v * samples;
      mass += v;
    }
  }
  // Pool bins with expected < 5 (pbrt-v4); a sample where the pdf integrates to zero is a failure.
  ChiSquareResult r{1.0, 0, false, mass};
  double pooled_obs = 0.0, pooled_exp = 0.0, chsq = 0.0;
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    if (expected[i] == 0.0) {
      if (observed[i] > 0) r.sampled_where_pdf_zero = true;
      continue;
    }
    if (expected[i] < 5.0) {
      pooled_obs += observed[i];
      pooled_exp += expected[i];
      continue;
    }
    const double d = observed[i] - expected[i];
    chsq += d * d / expected[i];
    ++kept;
  }
  if (pooled_exp > 0.0) {
    const double d = pooled_obs - pooled_exp;
    chsq += d * d / pooled_exp;
    ++kept;
  }
  r.dof = kept - 1;
  r.p_value = gamma_q(0.5 * r.dof, 0.5 * chsq);
  return r;
}

const std::vector<Config>& chi_square_configs() {
  static const std::vector<Config> c = {
      {{1, 1, 1}, 0.0f, 1.0f, 30},          {{1, 1, 1}, 0.0f, 1.0f, 88},
      {{0.8f, 0.2f, 0.1f}, 0.0f, 0.3f, 60}, {{1, 1, 1}, 0.0f, 0.05f, 45},
      {{1, 1, 1}, 0.0f, 0.05f, 85},         {{1.0f, 0.78f, 0.34f}, 1.0f, 0.3f, 45},
      {{1, 1, 1}, 1.0f, 1.0f, 0},           {{1, 1, 1}, 1.0f, 1.0f, 80},
      {{1, 1, 1}, 1.0f, 0.05f, 20},         {{0.9f, 0.9f, 0.9f}, 1.0f, 0.05f, 86},
      {{0.5f, 0.5f, 0.5f}, 0.5f, 0.5f, 70}, {{0.2f, 0.6f, 0.9f}, 0.3f, 0.3f, 5},
  };
  return c;
}

TEST(BsdfChiSquare, SampleMatchesPdf) {
  const auto& configs = chi_square_configs();
  // Each config is tested with two binnings; Sidak correction over all of them.
  const int tests = 2 * static_cast<int>(configs.size());
  const double alpha = 1.0 - std::pow(1.0 - 0.01, 1.0 / tests);
  double min_p = 1.0;
  for (size_t k = 0; k < configs.size(); ++k) {
    const Config& c = configs[k];
    const Bsdf bsdf = make_bsdf(c);
    const V3f wo = wo_of(c.theta_o_deg);
    const V3f mirror(-wo.x, -wo.y, wo.z);
    for (const Binning& bin : {cos_phi_binning(), log_polar_binning(mirror)}) {
      const ChiSquareResult r = chi_square(bsdf, bin, 1000000, 1234u + static_cast<uint32_t>(k));
      std::printf("chi2 %-9s %-70s p = %.4f (dof %d, pdf mass %.4f)\n", bin.name.c_str(), describe(c).c_str(),
                  r.p_value, r.dof, r.mass);
      min_p = std::min(min_p, r.p_value);
      EXPECT_FALSE(r.sampled_where_pdf_zero) << describe(c);
      EXPECT_GT(r.p_value, alpha) << bin.name << " " << describe(c);
      EXPECT_LE(r.mass, 1.0 + 2e-3) << describe(c);
    }
  }
  std::printf("chi2: %d tests, Sidak threshold %.2e, smallest p %.4f\n", tests, alpha, min_p);
}

// The 2-D form that reuses the rescaled lobe choice must draw the same distribution: the configurations
// that mix a specular and a diffuse lobe, both binnings, Sidak-corrected.
TEST(BsdfChiSquare, OnePointSampleMatchesPdf) {
  const auto& configs = chi_square_configs();
  std::vector<size_t> mixed;
  for (size_t k = 0; k < configs.size(); ++k)
    if (configs[k].metallic < 1.0f) mixed.push_back(k);
  ASSERT_GE(mixed.size(), 4u);
  const double alpha = 1.0 - std::pow(1.0 - 0.01, 1.0 / (2.0 * mixed.size()));
  for (size_t k : mixed) {
    const Config& c = configs[k];
    const Bsdf bsdf = make_bsdf(c);
    const V3f wo = wo_of(c.theta_o_deg);
    const V3f mirror(-wo.x, -wo.y, wo.z);
    for (const Binning& bin : {cos_phi_binning(), log_polar_binning(mirror)}) {
      const ChiSquareResult r = chi_square(bsdf, bin, 1000000, 777u + static_cast<uint32_t>(k), true);
      EXPECT_FALSE(r.sampled_where_pdf_zero) << describe(c);
      EXPECT_GT(r.p_value, alpha) << bin.name << " " << describe(c);
    }
  }
}

// A deliberately wrong pdf must be detected, or the test above proves nothing.
TEST(BsdfChiSquare, DetectsAWrongPdf) {
  const Config c{{1, 1, 1}, 0.0f, 0.3f, 40};
  const Bsdf bsdf = make_bsdf(c);
  const Bsdf wider = make_bsdf({{1, 1, 1}, 0.0f, 0.33f, 40});
  // Samples from `bsdf`, expected counts from `wider`'s pdf.
  struct Mixed {
    const Bsdf& s;
    const Bsdf& p;
  };
  Binning bin = cos_phi_binning();
  const int samples = 1000000;
  std::vector<double> observed(bin.nx * bin.ny, 0.0);
  Rng rng(7);
  const double dx = (bin.x1 - bin.x0) / bin.nx, dy = (bin.y1 - bin.y0) / bin.ny;
  for (int i = 0; i < samples; ++i) {
    BsdfSample s;
    const float ul = rng.next();
    const Imath::V2f u(rng.next(), rng.next());
    if (!bsdf.sample(ul, u, s)) continue;
    double x, y;
    bin.to_xy(s.wi, x, y);
    observed[std::clamp(int((x + 1) / dx), 0, bin.nx - 1) * bin.ny + std::clamp(int(y / dy), 0, bin.ny - 1)] += 1;
  }
  // Reuse chi_square's statistics by comparing against the wrong pdf through a full run.
  const ChiSquareResult right = chi_square(bsdf, bin, samples, 7);
  EXPECT_GT(right.p_value, 1e-3);
  // The wrong model: a BSDF whose pdf differs slightly (roughness 0.33 instead of 0.3).
  double chsq = 0.0;
  int kept = 0;
  for (int ix = 0; ix < bin.nx; ++ix)
    for (int iy = 0; iy < bin.ny; ++iy) {
      const double xa = bin.x0 + ix * dx, ya = bin.y0 + iy * dy;
      const Fn outer = [&](double x) {
        return adaptive_simpson([&](double y) { return double(wider.pdf(bin.dir(x, y))); }, ya, ya + dy, 1e-7, 6);
      };
      const double e = adaptive_simpson(outer, xa, xa + dx, 1e-7, 6) * samples;
      if (e < 5.0) continue;
      const double d = observed[ix * bin.ny + iy] - e;
      chsq += d * d / e;
      ++kept;
    }
  EXPECT_LT(gamma_q(0.5 * (kept - 1), 0.5 * chsq), 1e-6);
}

// ---- sample weights, energy, reciprocity ----------------------------------------------------------

// E[weight] under sample() (failures count as zero) = integral of eval over the sphere.
V3f sampled_albedo(const Bsdf& bsdf, int n, uint32_t seed) {
  Rng rng(seed);
  Imath::V3d sum(0.0);
  for (int i = 0; i < n; ++i) {
    const float ul = rng.next();
    const Imath::V2f u(rng.next(), rng.next());
    BsdfSample s;
    if (bsdf.sample(ul, u, s)) sum += Imath::V3d(s.weight.x, s.weight.y, s.weight.z);
  }
  return V3f(float(sum.x / n), float(sum.y / n), float(sum.z / n));
}

// Stratified uniform sampling of the upper hemisphere in (cos theta, phi); eval is zero below.
V3f uniform_albedo(const Bsdf& bsdf, int res, uint32_t seed) {
  Rng rng(seed);
  Imath::V3d sum(0.0);
  for (int i = 0; i < res; ++i)
    for (int j = 0; j < res; ++j) {
      const double c = (i + rng.next()) / res, phi = 2.0 * kPi * (j + rng.next()) / res;
      const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
      const V3f e = bsdf.eval(V3f(float(s * std::cos(phi)), float(s * std::sin(phi)), float(c)));
      sum += Imath::V3d(e.x, e.y, e.z);
    }
  const double scale = 2.0 * kPi / (double(res) * res);
  return V3f(float(sum.x * scale), float(sum.y * scale), float(sum.z * scale));
}

TEST(BsdfWeights, MeanWeightEqualsIntegralOfEval) {
  const std::vector<Config> configs = {
      {{1, 1, 1}, 0.0f, 1.0f, 30},          {{0.8f, 0.3f, 0.1f}, 0.0f, 0.3f, 75}, {{1, 1, 1}, 1.0f, 1.0f, 60},
      {{0.9f, 0.6f, 0.3f}, 1.0f, 0.3f, 30}, {{0.5f, 0.5f, 0.5f}, 0.5f, 0.6f, 80}, {{1, 1, 1}, 1.0f, 0.6f, 0},
  };
  for (size_t k = 0; k < configs.size(); ++k) {
    const Bsdf bsdf = make_bsdf(configs[k]);
    const V3f a = sampled_albedo(bsdf, 1000000, 11u + uint32_t(k));
    const V3f b = uniform_albedo(bsdf, 1000, 99u + uint32_t(k));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 0.01 * b[c] + 1e-4) << describe(configs[k]) << " channel " << c;
  }
}

TEST(BsdfEnergy, WhiteAlbedoNeverExceedsOne) {
  double worst = 0.0;
  std::string worst_config;
  for (float r : {0.0f, 0.05f, 0.1f, 0.2f, 0.3f, 0.5f, 0.7f, 1.0f})
    for (float m : {0.0f, 0.5f, 1.0f})
      for (float th : {0.0f, 45.0f, 66.0f, 80.0f, 87.0f}) {
        const Config c{{1, 1, 1}, m, r, th};
        const V3f a = sampled_albedo(make_bsdf(c), 100000, 5u);
        if (a.x > worst) {
          worst = a.x;
          worst_config = describe(c);
        }
        EXPECT_LE(a.x, 1.0f + 0.01f) << describe(c);
        EXPECT_GE(a.x, 0.0f);
      }
  std::printf("largest white directional albedo over 120 configs: %.4f (%s)\n", worst, worst_config.c_str());
}

TEST(BsdfEnergy, WhiteFurnace) {
  std::printf("white furnace directional albedo (uniform-sphere integral of eval):\n");
  for (float th : {0.0f, 45.0f, 70.0f, 85.0f}) {
    const float dielectric = uniform_albedo(make_bsdf({{1, 1, 1}, 0.0f, 1.0f, th}), 800, 3).x;
    const float metal_ms = uniform_albedo(make_bsdf({{1, 1, 1}, 1.0f, 1.0f, th}, true), 800, 3).x;
    const float metal_ss = uniform_albedo(make_bsdf({{1, 1, 1}, 1.0f, 1.0f, th}, false), 800, 3).x;
    const float metal_ss_half = uniform_albedo(make_bsdf({{1, 1, 1}, 1.0f, 0.5f, th}, false), 800, 3).x;
    const float metal_ms_half = uniform_albedo(make_bsdf({{1, 1, 1}, 1.0f, 0.5f, th}, true), 800, 3).x;
    std::printf(
        "  theta_o %2.0f: white dielectric r=1 %.4f | white metal r=1 with MS %.4f without %.4f | "
        "r=0.5 with %.4f without %.4f\n",
        th, dielectric, metal_ms, metal_ss, metal_ms_half, metal_ss_half);
    EXPECT_NEAR(dielectric, 1.0f, 0.02f) << th;
    EXPECT_NEAR(metal_ms, 1.0f, 0.02f) << th;
    EXPECT_NEAR(metal_ms_half, 1.0f, 0.02f) << th;
    EXPECT_LT(metal_ss, 0.95f) << "single scattering must lose energy at roughness 1, theta " << th;
    EXPECT_LT(metal_ss, metal_ms);
  }
}

TEST(BsdfEnergy, GreyDielectricReflectsLessThanWhite) {
  const float white = uniform_albedo(make_bsdf({{1, 1, 1}, 0.0f, 0.5f, 30}), 600, 1).x;
  const float grey = uniform_albedo(make_bsdf({{0.5f, 0.5f, 0.5f}, 0.0f, 0.5f, 30}), 600, 1).x;
  EXPECT_LT(grey, white - 0.3f);
  EXPECT_GT(grey, 0.5f);  // half the diffuse energy plus the specular's few per cent
}

// KHR_materials_specular specularFactor 0 on a dielectric leaves exactly a Lambertian base (the
// benchmark's "lambert" override): f cos = base cos / pi everywhere, samples cosine-distributed with
// weight = base; 0.5 gives half the specular layer's reflectance back to the diffuse base.
TEST(BsdfSpecularFactor, ZeroIsExactlyLambertian) {
  Rng rng(5);
  for (float th : {0.0f, 40.0f, 80.0f}) {
    SurfaceSample s;
    s.base_color = V3f(0.8f, 0.5f, 0.2f);
    s.metallic = 0.0f;
    s.roughness = 0.6f;
    s.specular = 0.0f;
    const Bsdf b(s, wo_of(th));
    for (int k = 0; k < 200; ++k) {
      const float ct = rng.next(), phi = 2 * static_cast<float>(kPi) * rng.next();
      const float st = std::sqrt(1 - ct * ct);
      const V3f wi(st * std::cos(phi), st * std::sin(phi), ct);
      float pdf;
      const V3f f = b.eval(wi, pdf);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], s.base_color[c] * ct / kPi, 1e-6) << th;
      EXPECT_NEAR(pdf, ct / kPi, 1e-6);
      BsdfSample bs;
      if (b.sample(Imath::V2f(rng.next(), rng.next()), bs)) {
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(bs.weight[c], s.base_color[c], 1e-4);
      }
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.albedo()[c], s.base_color[c], 1e-6);
  }
  // Half the specular factor: a white dielectric still conserves energy, the specular share halves.
  for (float spec : {1.0f, 0.5f}) {
    SurfaceSample s;
    s.base_color = V3f(1.0f);
    s.metallic = 0.0f;
    s.roughness = 0.3f;
    s.specular = spec;
    s.shading_normal = s.geometric_normal = V3f(0, 0, 1);
    EXPECT_NEAR(uniform_albedo(Bsdf(s, wo_of(30)), 600, 2).x, 1.0f, 0.02f) << spec;
  }
}

TEST(BsdfReciprocity, FIsSymmetric) {
  Rng rng(42);
  for (float r : {0.05f, 0.3f, 0.7f, 1.0f})
    for (float m : {0.0f, 0.4f, 1.0f}) {
      SurfaceSample s;
      s.base_color = V3f(0.7f, 0.5f, 0.2f);
      s.metallic = m;
      s.roughness = r;
      for (int k = 0; k < 200; ++k) {
        const auto dir = [&]() {
          const float c = 0.05f + 0.95f * rng.next(), phi = float(2.0 * kPi) * rng.next();
          const float sn = std::sqrt(1.0f - c * c);
          return V3f(sn * std::cos(phi), sn * std::sin(phi), c);
        };
        const V3f a = dir(), b = dir();
        const V3f fab = Bsdf(s, a).eval(b) / b.z;
        const V3f fba = Bsdf(s, b).eval(a) / a.z;
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(fab[c], fba[c], 2e-3f * std::max(fab[c], 1e-3f)) << r << " " << m;
      }
    }
}

TEST(BsdfGeometry, NothingBelowTheGeometricHorizon) {
  SurfaceSample s;
  s.shading_normal = V3f(0.3f, 0.0f, 1.0f).normalized();  // a tilted (normal-mapped) shading normal
  s.geometric_normal = V3f(0, 0, 1);
  const Bsdf bsdf(s, V3f(0.6f, 0.0f, 0.8f));
  const V3f below = V3f(0.99f, 0.0f, -0.1f).normalized();  // above the shading, below the geometric horizon
  EXPECT_GT(below.dot(s.shading_normal), 0.0f);
  EXPECT_EQ(bsdf.eval(below), V3f(0.0f));
  EXPECT_EQ(bsdf.pdf(below), 0.0f);
  Rng rng(3);
  for (int i = 0; i < 20000; ++i) {
    BsdfSample out;
    if (bsdf.sample(rng.next(), Imath::V2f(rng.next(), rng.next()), out)) {
      ASSERT_GT(out.wi.dot(s.geometric_normal), 0.0f);
    }
  }
}

TEST(BsdfMirror, RoughnessZeroIsANearMirror) {
  const Bsdf bsdf = make_bsdf({{0.9f, 0.6f, 0.3f}, 1.0f, 0.0f, 45});
  const V3f mirror = V3f(-wo_of(45).x, 0.0f, wo_of(45).z);
  Rng rng(9);
  int within_half_degree = 0, within_two_degrees = 0;
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    BsdfSample out;
    ASSERT_TRUE(bsdf.sample(rng.next(), Imath::V2f(rng.next(), rng.next()), out));
    ASSERT_TRUE(std::isfinite(out.weight.x) && std::isfinite(out.pdf) && out.pdf > 0.0f);
    if (out.wi.dot(mirror) > std::cos(0.5f * float(kPi) / 180.0f)) ++within_half_degree;
    if (out.wi.dot(mirror) > std::cos(2.0f * float(kPi) / 180.0f)) ++within_two_degrees;
    // Specular samples carry F G2 / G1 ~ F0 (Schlick at 45 degrees is within 1% of F0 here); the
    // negligible multiple-scattering lobe carries almost nothing.
    if (out.weight.x > 1e-3f) {
      ASSERT_NEAR(out.weight.x, 0.9f, 0.02f);
      ASSERT_NEAR(out.weight.z, 0.3f, 0.02f);
    }
  }
  // alpha = 1e-3, P(tan theta_h < t) = t^2 / (alpha^2 + t^2) for the cosine-weighted GGX: 95.0% of
  // half-vectors within 0.25 degrees (wi within 0.5), 99.7% within 1 degree (wi within 2); GGX's tails
  // are long. Measured with visible normals at 45 degrees: 96.6%.
  EXPECT_GT(within_half_degree, 0.94 * n);
  EXPECT_GT(within_two_degrees, 0.99 * n);
}

TEST(BsdfTables, GgxAlbedoTableMatchesKnownValues) {
  // F = 1: a mirror loses nothing. For alpha = 1 at normal incidence D = 1/pi and only half-vectors
  // within 45 degrees reflect above the horizon; the 1-D integral of h_z / (pi (1 + Lambda(2 theta_h)))
  // is exactly 1 - ln 2 = 0.3069 (checked independently by quadrature).
  EXPECT_NEAR(ggx_directional_albedo(1.0f, 1e-3f), 1.0f, 2e-3f);
  EXPECT_NEAR(ggx_directional_albedo(1.0f, 1.0f), 1.0f - std::log(2.0f), 3e-3f);
  EXPECT_GT(ggx_directional_albedo(1.0f, 0.25f), ggx_directional_albedo(1.0f, 1.0f) + 0.2f);
  EXPECT_LT(ggx_average_albedo(1.0f), ggx_average_albedo(0.25f));
  EXPECT_GT(ggx_average_albedo(1e-3f), 0.99f);
}

TEST(BsdfFrame, OrthonormalBasisIsRightHandedForEveryNormal) {
  // Duff et al.'s basis has no branch: it must hold at the poles (n.z = -1 is where older forms divide
  // by zero) and everywhere between.
  std::mt19937 rng(7);
  std::normal_distribution<float> g;
  std::vector<V3f> normals = {V3f(0, 0, 1), V3f(0, 0, -1), V3f(1, 0, 0), V3f(0, -1, 0), V3f(1e-7f, 0, -1).normalized()};
  for (int i = 0; i < 2000; ++i) normals.push_back(V3f(g(rng), g(rng), g(rng)).normalized());
  for (const V3f& n : normals) {
    V3f t, b;
    orthonormal_basis(n, t, b);
    ASSERT_NEAR(t.length(), 1.0f, 1e-5f);
    ASSERT_NEAR(b.length(), 1.0f, 1e-5f);
    ASSERT_NEAR(t.dot(n), 0.0f, 1e-5f);
    ASSERT_NEAR(b.dot(n), 0.0f, 1e-5f);
    ASSERT_NEAR(t.dot(b), 0.0f, 1e-5f);
    ASSERT_GT(t.cross(b).dot(n), 1.0f - 1e-5f);
  }
}

TEST(BsdfFrame, CosineLocalHasTheCosineDensity) {
  // Under the density cos / pi: E[z] = 2/3, E[z^2] = 1/2, and the azimuth is uniform (E[x] = E[y] = 0).
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int n = 200000;
  double z = 0, z2 = 0, x = 0, y = 0;
  for (int i = 0; i < n; ++i) {
    const V3f l = cosine_local(Imath::V2f(u(rng), u(rng)));
    ASSERT_NEAR(l.length(), 1.0f, 1e-5f);
    ASSERT_GE(l.z, 0.0f);
    z += l.z, z2 += l.z * l.z, x += l.x, y += l.y;
  }
  // Standard errors: about 0.0005 for the moments of z, 0.0013 for x and y.
  EXPECT_NEAR(z / n, 2.0 / 3.0, 0.003);
  EXPECT_NEAR(z2 / n, 0.5, 0.003);
  EXPECT_NEAR(x / n, 0.0, 0.006);
  EXPECT_NEAR(y / n, 0.0, 0.006);
}

}  // namespace
}  // namespace gt::render
