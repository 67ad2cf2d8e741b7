// The photon-transfer analysis recovers the configured detector from
// simulated stacks (issue: Bayer CMOS detector, acceptance 2).
//
// The simulated camera is the default thesis prototype on a 256×256 window
// (16,384 pixels per R/B channel, 32,768 G), with every fixed pattern on.
// Each recovered value must lie within 3 of its own standard errors of the
// configured truth; the standard errors come from the stack itself (the
// variance of the variance estimates, propagated) — see photon_transfer.h.
#include "calib/photon_transfer.h"

#include <array>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/errors.h"
#include "detector/detector_model.h"
#include "detector/frame_sources.h"

namespace starsim::calib {
namespace {

using detector::DetectorModel;
using detector::DetectorParams;
using detector::ExposureRequest;
using detector::Frame;

constexpr int kSize = 256;
constexpr int kFramesPerStack = 16;
constexpr int kLevels = 20;
constexpr std::array<double, 3> kLampRgb = {0.8, 1.0, 0.6};  // a lamp redder than blue, through the R/G/B filters

// Photo-electrons of flat level `level` in a channel of unit lamp gain.
double LevelElectrons(const DetectorParams& p, int level) { return p.full_well_e * 1.25 / 0.6 * level / kLevels; }

ExposureRequest Request(double exposure_s, uint64_t frame) {
  ExposureRequest r;
  r.exposure_s = exposure_s;
  r.seed = 2024;
  r.frame = frame;
  r.sensor_width_px = kSize;
  r.sensor_height_px = kSize;
  r.threads = 0;
  return r;
}

struct Simulated {
  DetectorParams truth;
  PhotonTransferInput input;
};

Simulated Simulate(DetectorParams p) {
  Simulated s{p, {}};
  const DetectorModel det(p);
  uint64_t frame = 0;
  const double flat_t = 0.1;
  detector::FlatIllumination lamp;
  lamp.channel_gain = kLampRgb;
  // 20 levels from dark to beyond the blue full well, equally spaced.
  for (int level = 1; level <= kLevels; ++level) {
    lamp.rate_e_per_s = LevelElectrons(p, level) / flat_t;
    std::vector<Frame> stack;
    for (int k = 0; k < kFramesPerStack; ++k) stack.push_back(detector::ExposeFlat(det, lamp, kSize, kSize, Request(flat_t, frame++)));
    s.input.flat_levels.push_back(std::move(stack));
  }
  for (int k = 0; k < kFramesPerStack; ++k) s.input.dark_at_flat_exposure.push_back(det.ExposeDark(kSize, kSize, Request(flat_t, frame++)));
  for (double t : {0.1, 0.5, 1.0, 2.0}) {
    std::vector<Frame> stack;
    for (int k = 0; k < kFramesPerStack; ++k) stack.push_back(det.ExposeDark(kSize, kSize, Request(t, frame++)));
    s.input.dark_series.push_back(std::move(stack));
  }
  return s;
}

// The default camera's stacks, simulated once for the tests that share them.
const Simulated& DefaultCamera() {
  static const Simulated sim = Simulate(DetectorParams{});
  return sim;
}

void ExpectRecovers(const Simulated& sim) {
  const PhotonTransferResult r = AnalysePhotonTransfer(sim.input);
  const DetectorParams& p = sim.truth;
  ASSERT_EQ(r.channels.size(), 3u);
  const DetectorModel det(p);
  const auto& fp = det.Pattern(kSize, kSize);
  int64_t hot_truth = 0;
  for (uint8_t h : fp.hot) hot_truth += h;
  int64_t hot_found = 0, hot_truth_found = 0;
  for (const auto& ch : r.channels) {
    SCOPED_TRACE("channel " + ch.channel);
    EXPECT_NEAR(ch.gain_dn_per_e, p.SystemGainDnPerE(), 3 * ch.gain_se);
    EXPECT_NEAR(ch.read_noise_e, p.read_noise_e, 3 * ch.read_noise_se);
    EXPECT_NEAR(ch.dark_current_e_per_s, p.dark_current_e_per_s, 3 * ch.dark_current_se);
    EXPECT_NEAR(ch.dsnu_e_per_s, p.dsnu_e_per_s, 3 * ch.dsnu_per_s_se);
    EXPECT_NEAR(ch.prnu_fraction, p.prnu_fraction, 3 * ch.prnu_se);
    EXPECT_NEAR(ch.black_level_dn, p.black_level_dn, 0.05);
    // Saturation capacity: the variance peaks at the last level whose
    // shot-noise spread stays below the full well, so within one level step
    // (plus 3σ = 3√FW of shot noise) below it.
    const int c = ch.channel == "R" ? 0 : ch.channel == "G" ? 1 : 2;
    const double step_e = kLampRgb[c] * LevelElectrons(p, 1);
    EXPECT_GT(ch.saturation_capacity_e, p.full_well_e - step_e - 3 * std::sqrt(p.full_well_e));
    EXPECT_LT(ch.saturation_capacity_e, p.full_well_e);
    // The standard errors are meaningful: a few percent at most here.
    EXPECT_LT(ch.gain_se / ch.gain_dn_per_e, 0.01);
    EXPECT_LT(ch.prnu_se / ch.prnu_fraction, 0.1);
    hot_found += ch.hot_pixels;
    // Pixels flagged hot are hot pixels or the far tail of the log-normal
    // DSNU (an analysis cannot tell a 35 e⁻/s pixel from a weak hot one).
    for (int32_t i : ch.hot_pixel_indices) {
      hot_truth_found += fp.hot[i];
      if (!fp.hot[i]) EXPECT_GT(fp.dark_e_per_s.data[i], p.dark_current_e_per_s + 5 * p.dsnu_e_per_s);
    }
  }
  EXPECT_EQ(hot_truth_found, hot_truth);  // every hot pixel found
  EXPECT_LE(hot_found - hot_truth, 5);
}

TEST(PhotonTransfer, RecoversTheDefaultCameraInEveryChannel) {
  ExpectRecovers(DefaultCamera());
}

TEST(PhotonTransfer, RecoversAHigherGainNoisierCamera) {
  DetectorParams p;
  p.analog_gain = 2.0;
  p.read_noise_e = 6.0;
  p.full_well_e = 3000;  // 2 × 0.618 × 3000 + 100 < 4095
  p.prnu_fraction = 0.015;
  p.dark_current_e_per_s = 40;
  p.dsnu_e_per_s = 8;
  ExpectRecovers(Simulate(p));
}

TEST(PhotonTransfer, WritesCurveResultsAndPlot) {
  const Simulated& sim = DefaultCamera();
  const auto dir = std::filesystem::temp_directory_path() / ("starsim_ptc_" + std::to_string(::getpid()));
  WritePhotonTransferReport(AnalysePhotonTransfer(sim.input), dir.string());
  EXPECT_TRUE(std::filesystem::file_size(dir / "ptc.png") > 1000);
  EXPECT_TRUE(std::filesystem::file_size(dir / "ptc.csv") > 100);
  EXPECT_TRUE(std::filesystem::file_size(dir / "ptc.json") > 100);
  std::filesystem::remove_all(dir);
}

TEST(PhotonTransfer, RejectsTooFewLevelsAndMismatchedFrames) {
  const Simulated& sim = DefaultCamera();
  PhotonTransferInput few = sim.input;
  few.flat_levels.resize(5);
  EXPECT_THROW(AnalysePhotonTransfer(few), InputError);
  PhotonTransferInput mixed = sim.input;
  mixed.flat_levels[3][1].dn = Image<uint16_t>(128, 128);
  try {
    AnalysePhotonTransfer(mixed);
    FAIL() << "accepted frames of different sizes";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "photon transfer: frame size: frames differ in size (got 128x128; accepted: 256x256 like the first frame)");
  }
  PhotonTransferInput one_frame = sim.input;
  one_frame.dark_at_flat_exposure.resize(1);
  EXPECT_THROW(AnalysePhotonTransfer(one_frame), InputError);
}

}  // namespace
}  // namespace starsim::calib
