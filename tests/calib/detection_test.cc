// The k·σ detector on synthetic frames, and bad input (issue 5).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "calib/cramer_rao.h"
#include "calib/detection.h"
#include "core/errors.h"
#include "tests/calib/synthetic_frame.h"

namespace starsim::calib {
namespace {

using testing::SynthCamera;
using testing::SynthStar;

const optics::GaussianPsf& DefaultPsf() {
  static const optics::GaussianPsf psf(testing::DefaultPsfShape());
  return psf;
}

SynthCamera Camera(int size) {
  SynthCamera cam;
  cam.width_px = cam.height_px = size;
  cam.background_e = testing::DefaultBackgroundElectrons();
  return cam;
}

TEST(Detection, FindsAGridOfStarsWithTheirPositions) {
  const SynthCamera cam = Camera(256);
  std::vector<SynthStar> stars;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) stars.push_back({30.3 + 45 * i, 28.7 + 45 * j, testing::DefaultStarElectrons(4.0 + 0.1 * (i + j))});
  }
  const MeasureResult r = MeasureStars(testing::MakeFrame(DefaultPsf(), cam, stars, 2, 0), MeasureOptions{});
  ASSERT_EQ(r.stars.size(), stars.size());
  for (const SynthStar& s : stars) {
    double best = 1e9;
    for (const StarMeasurement& m : r.stars) best = std::min(best, std::hypot(m.centroid.x_px - s.x_px, m.centroid.y_px - s.y_px));
    CrbRequest q;
    q.x_px = s.x_px, q.y_px = s.y_px, q.star_e = s.star_e, q.background_e = cam.background_e;
    const CrbResult b = CentroidCramerRao(DefaultPsf(), q);
    // r²/σ² ~ χ²(2) for an efficient estimator: P(r > 4 √2 σ) = e⁻¹⁶.
    EXPECT_LT(best, 4 * std::hypot(b.sigma_x_px, b.sigma_y_px)) << "SNR " << b.snr;
  }
}

TEST(Detection, PureNoiseGivesFewFalseDetections) {
  // 5.5σ on the smoothed 2×2-binned image: the expected number of noise
  // peaks of a smoothed Gaussian field above u (its Euler characteristic,
  // ≈ u e^{−u²/2} / ((2π)^{3/2} 2 s²) per bin for a kernel of s ≈ 0.7 bins)
  // is 1e-7 per bin, 0.03 per 1024² frame; 10 frames must give <= 2.
  const SynthCamera cam = Camera(1024);
  int false_total = 0;
  for (uint64_t t = 0; t < 10; ++t) {
    const DetectionResult r = DetectStars(testing::MakeFrame(DefaultPsf(), cam, {}, 4, t), DetectionOptions{});
    false_total += static_cast<int>(r.stars.size());
    if (r.stars.empty()) EXPECT_FALSE(r.message.empty());
    EXPECT_NEAR(r.noise_e, std::sqrt(12.2 + 25 + 1 / 12.0 / 0.25), 0.5);
  }
  std::printf("false detections in 10 noise frames of 1024^2: %d\n", false_total);
  EXPECT_LE(false_total, 2);
}

TEST(Detection, HotPixelIsNotAStar) {
  const SynthCamera cam = Camera(64);
  detector::Frame f = testing::MakeFrame(DefaultPsf(), cam, {}, 4, 0);
  f.dn.at(30, 31) = 2000;
  EXPECT_TRUE(DetectStars(f, DetectionOptions{}).stars.empty());
}

TEST(Detection, SaturatedStarIsFlagged) {
  const SynthCamera cam = Camera(64);
  const detector::Frame f = testing::MakeFrame(DefaultPsf(), cam, {{32.2, 31.6, testing::DefaultStarElectrons(0.0)}}, 4, 0);
  const DetectionResult r = DetectStars(f, DetectionOptions{});
  ASSERT_EQ(r.stars.size(), 1u);
  EXPECT_TRUE(r.stars[0].saturated);
}

void ExpectInputError(const detector::Frame& f, const std::string& fragment) {
  try {
    DetectStars(f, DetectionOptions{});
    ADD_FAILURE() << "no error for " << fragment;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Detection, BadFramesGiveClearErrors) {
  const SynthCamera cam = Camera(64);
  const detector::Frame good = testing::MakeFrame(DefaultPsf(), cam, {}, 4, 0);
  detector::Frame f = good;
  f.dn.data.resize(100);
  ExpectInputError(f, "size does not match");
  f = good;
  f.meta.adc_bits = 10;  // 12-bit data labelled 10-bit: values above 1023
  for (auto& v : f.dn.data) v = static_cast<uint16_t>(v + 1000);
  ExpectInputError(f, "exceed the frame's bit depth");
  f = good;
  std::fill(f.dn.data.begin(), f.dn.data.end(), 0);
  ExpectInputError(f, "all zero");
  f = good;
  std::fill(f.dn.data.begin(), f.dn.data.end(), 4095);
  ExpectInputError(f, "saturated everywhere");
  f = good;
  f.meta.gain_dn_per_e = 0;
  ExpectInputError(f, "gain_dn_per_e");
  f = good;
  f.dn = Image<uint16_t>(4, 4, 100);
  f.dn.at(1, 1) = 200;
  ExpectInputError(f, "too small");
  DetectionOptions o;
  o.k_sigma = -1;
  EXPECT_THROW(DetectStars(good, o), InputError);
}

TEST(Detection, NoStarsIsAnAnswerNotAnError) {
  const SynthCamera cam = Camera(64);
  const MeasureResult r = MeasureStars(testing::MakeFrame(DefaultPsf(), cam, {}, 8, 0), MeasureOptions{});
  EXPECT_TRUE(r.stars.empty());
  EXPECT_NE(r.message.find("no stars"), std::string::npos);
}

}  // namespace
}  // namespace starsim::calib
