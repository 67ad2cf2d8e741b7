// Photon-transfer statistics of the first detector version.
#include "detector/detector_model.h"

#include <cmath>

#include <gtest/gtest.h>

namespace starsim::detector {
namespace {

struct Stats {
  double mean, var;
};

Stats FrameStats(const Frame& f) {
  double s = 0, s2 = 0;
  const int64_t n = f.dn.size();
  for (uint16_t v : f.dn.data) {
    s += v;
    s2 += static_cast<double>(v) * v;
  }
  const double mean = s / n;
  return {mean, (s2 - n * mean * mean) / (n - 1)};
}

ExposureRequest Request(int w, int h) {
  ExposureRequest r;
  r.exposure_s = 0.5;
  r.seed = 99;
  r.sensor_width_px = w;
  r.sensor_height_px = h;
  return r;
}

TEST(DetectorModel, PhotonTransferMeanAndVariance) {
  // Uniform light of μ e⁻: DN mean = black + g (μ + μ_dark); DN variance =
  // g² (μ + μ_dark + σ_read²) + 1/12 (quantisation), EMVA 1288 eq. (6).
  DetectorParams p;
  p.gain_dn_per_e = 0.7;
  p.read_noise_e = 4.0;
  p.dark_current_e_per_s = 20.0;
  p.black_level_dn = 100;
  const DetectorModel det(p);
  const int w = 512, h = 512;
  const double mu_e = 900.0;
  const Frame f = det.Expose(Image<float>(w, h, static_cast<float>(mu_e)), Request(w, h));
  const Stats s = FrameStats(f);
  const double n = static_cast<double>(w) * h;
  const double mean_e = mu_e + 20.0 * 0.5;
  const double var_dn = p.gain_dn_per_e * p.gain_dn_per_e * (mean_e + 16.0) + 1.0 / 12.0;
  const double mean_dn = p.black_level_dn + p.gain_dn_per_e * mean_e;
  EXPECT_NEAR(s.mean, mean_dn, 3.0 * std::sqrt(var_dn / n));
  // Standard error of a sample variance of a near-normal variable: σ² √(2/(n−1)).
  EXPECT_NEAR(s.var, var_dn, 3.0 * var_dn * std::sqrt(2.0 / (n - 1)));
}

TEST(DetectorModel, DarkFrameIsPoissonDarkPlusRead) {
  DetectorParams p;
  p.gain_dn_per_e = 1.0;
  p.read_noise_e = 0.0;
  p.dark_current_e_per_s = 6.0;
  p.black_level_dn = 10;
  const DetectorModel det(p);
  const Frame f = det.Expose(Image<float>(400, 400, 0.0f), Request(400, 400));
  const Stats s = FrameStats(f);
  const double n = 160000, mu = 3.0;  // 6 e⁻/s × 0.5 s, integer DN: exact Poisson
  EXPECT_NEAR(s.mean, 10 + mu, 3 * std::sqrt(mu / n));
  EXPECT_NEAR(s.var, mu, 3 * std::sqrt((mu * (1 + 3 * mu) - mu * mu) / n));
}

TEST(DetectorModel, SaturationAndClipping) {
  DetectorParams p;
  p.full_well_e = 1000;
  p.gain_dn_per_e = 2.0;  // full well = 2000 DN + black < 4095
  p.black_level_dn = 100;
  p.read_noise_e = 0.0;
  p.dark_current_e_per_s = 0.0;
  const DetectorModel det(p);
  const Frame f = det.Expose(Image<float>(8, 8, 1e6f), Request(8, 8));
  for (uint16_t v : f.dn.data) EXPECT_EQ(v, 2100);
  p.gain_dn_per_e = 10.0;  // now the ADC clips at 4095
  const Frame g = DetectorModel(p).Expose(Image<float>(8, 8, 1e6f), Request(8, 8));
  for (uint16_t v : g.dn.data) EXPECT_EQ(v, 4095);
  EXPECT_EQ(g.MaxDn(), 4095);
}

TEST(DetectorModel, IdenticalOnOneAndTwoThreadsAndInWindows) {
  const DetectorModel det{DetectorParams{}};
  const int w = 300, h = 200;
  Image<float> light(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) light.at(x, y) = static_cast<float>(5 + (x * 7 + y * 3) % 500);
  ExposureRequest r = Request(w, h);
  r.threads = 1;
  const Frame one = det.Expose(light, r);
  r.threads = 2;
  const Frame two = det.Expose(light, r);
  EXPECT_EQ(one.dn.data, two.dn.data);
  // A window sees the same numbers as the same pixels of the full frame.
  Image<float> sub(50, 40);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 50; ++x) sub.at(x, y) = light.at(x + 123, y + 77);
  r.origin_x_px = 123;
  r.origin_y_px = 77;
  const Frame win = det.Expose(sub, r);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 50; ++x) ASSERT_EQ(win.dn.at(x, y), one.dn.at(x + 123, y + 77));
}

}  // namespace
}  // namespace starsim::detector
