// Dark reference and Healey–Kondepudy gain map against the simulated
// detector's truth (issue: detector calibration, acceptance 1 and 2).
#include "calib/dark_fpn.h"

#include <cmath>
#include <cstdio>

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

constexpr int kSize = 192;

ExposureRequest Request(double exposure_s, uint64_t frame) {
  ExposureRequest r;
  r.exposure_s = exposure_s;
  r.seed = 77;
  r.frame = frame;
  r.sensor_width_px = kSize;
  r.sensor_height_px = kSize;
  return r;
}

TEST(DarkReference, ErrorIsTheTemporalNoiseOverRootN) {
  DetectorParams p;
  p.hot_pixel_fraction = 0;  // their shot noise would dominate the RMS
  const DetectorModel det(p);
  const int n_dark = 64;
  DarkReferenceBuilder builder;
  for (int k = 0; k < n_dark; ++k) builder.Add(det.ExposeDark(kSize, kSize, Request(1.0, k)));
  const DarkReference ref = builder.Finish();
  const Image<float> truth_e = det.ExpectedElectrons(Image<float>(kSize, kSize, 0.0f), Request(1.0, 0));
  const double g = p.SystemGainDnPerE();
  double err2 = 0, floor2 = 0;
  for (size_t i = 0; i < truth_e.data.size(); ++i) {
    const double truth_dn = p.black_level_dn + g * truth_e.data[i];
    err2 += std::pow(ref.dark_dn.data[i] - truth_dn, 2);
    // σ_temporal² = g² (μ_dark + σ_read²) + 1/12 per frame.
    floor2 += (g * g * (truth_e.data[i] + p.read_noise_e * p.read_noise_e) + 1.0 / 12.0) / n_dark;
  }
  const double ratio = std::sqrt(err2 / floor2);
  EXPECT_LT(ratio, 1.2);   // acceptance 2
  EXPECT_GT(ratio, 0.9);   // and it is the temporal floor that limits it
}

TEST(DarkReference, OpticalBlackBorderTracksABiasChange) {
  DetectorParams p;
  p.optical_black = {8, 8, 8, 8};
  p.black_level_drift_dn_per_c = 1.5;
  const DetectorModel det(p);
  DarkReferenceBuilder builder;
  for (int k = 0; k < 32; ++k) builder.Add(det.ExposeDark(kSize, kSize, Request(0.5, k)));
  const DarkReference ref = builder.Finish();
  ExposureRequest warm = Request(0.5, 100);
  warm.temperature_c = p.temperature_c + 4;  // bias +6 DN (dark current also grows 41%)
  const Frame f = det.ExposeDark(kSize, kSize, warm);
  const double ob = OpticalBlackMeanDn(f);
  // The border sees the bias shift plus the (small) dark growth.
  EXPECT_NEAR(ob - ref.ob_mean_dn, 6.0 + p.SystemGainDnPerE() * det.DarkElectrons(0.5) * (std::exp2(0.5) - 1), 0.3);
  double resid = 0;
  int n = 0;
  for (int y = 8; y < kSize - 8; ++y) for (int x = 8; x < kSize - 8; ++x) resid += f.dn.at(x, y) - ref.DarkAt(x, y, ob), ++n;
  // Without tracking the residual would be ≈ +6.4 DN; with it, the dark
  // growth of the map's spread only.
  EXPECT_NEAR(resid / n, 0.0, 0.3);
}

// Card positions: a mean level and a linear gradient that change each time
// the camera is "repositioned" (section 3.3), through a lamp weighted R/G/B.
struct Card {
  double rate_e_per_s, gradient_x, gradient_y;
};

std::vector<Card> CardPositions(int n1, double full_well_e, double exposure_s) {
  std::vector<Card> cards;
  for (int i = 0; i < n1; ++i) {
    const double angle = 2 * M_PI * i / n1;
    cards.push_back({full_well_e * (0.35 + 0.2 * std::sin(3.0 * angle)) / exposure_s, 0.3 * std::cos(angle), 0.3 * std::sin(angle)});
  }
  return cards;
}

TEST(HealeyKondepudy, GainMapReachesItsStatisticalFloor) {
  DetectorParams p;
  p.prnu_fraction = 0.01;
  p.hot_pixel_fraction = 0;
  const DetectorModel det(p);
  const double t = 0.1, g = p.SystemGainDnPerE();
  const int n_dark = 32, n1 = 16, n2 = 4, W = 19;
  DarkReferenceBuilder builder;
  uint64_t frame = 0;
  for (int k = 0; k < n_dark; ++k) builder.Add(det.ExposeDark(kSize, kSize, Request(t, frame++)));
  const DarkReference ref = builder.Finish();
  FpnEstimator fpn(ref, {W, 3.0});
  const auto cards = CardPositions(n1, p.full_well_e, t);
  const std::array<double, 3> lamp = {0.8, 1.0, 0.6};
  std::vector<Image<float>> card_light;
  for (const Card& c : cards) {
    detector::FlatIllumination ill{c.rate_e_per_s, lamp, c.gradient_x, c.gradient_y, 0.0};
    std::vector<Frame> frames;
    for (int k = 0; k < n2; ++k) frames.push_back(detector::ExposeFlat(det, ill, kSize, kSize, Request(t, frame++)));
    fpn.AddConfiguration(frames);
    card_light.push_back(detector::FlatLightElectrons(ill, p.bayer, t, kSize, kSize, Request(t, 0)));
  }
  const Image<float> k_hat = fpn.Finish();
  const auto& truth = det.Pattern(kSize, kSize);
  const Image<float> dark_e = det.ExpectedElectrons(Image<float>(kSize, kSize, 0.0f), Request(t, 0));
  // The floor per pixel (GainFloorVariance: the temporal error of the slopes
  // over n₁ positions, the dark reference's common error, and the window's
  // own PRNU mean). Pixels within W/2 of the edge are left out.
  GainFloorNoise noise{g, p.read_noise_e, p.prnu_fraction, n2, n_dark};
  detector::FrameMetadata geometry;
  geometry.bayer = p.bayer;
  double err2 = 0, floor2 = 0;
  int n = 0;
  for (int y = W / 2; y < kSize - W / 2; ++y) {
    for (int x = W / 2; x < kSize - W / 2; ++x) {
      const size_t i = static_cast<size_t>(y) * kSize + x;
      GainFloorSums sums;
      for (const auto& light : card_light) sums.Add(truth.prnu_gain.data[i], light.data[i], dark_e.data[i], noise);
      floor2 += GainFloorVariance(sums, dark_e.data[i], SameColourWindowCount(geometry, kSize, kSize, x, y, W), noise);
      err2 += std::pow(k_hat.data[i] - truth.prnu_gain.data[i], 2);
      ++n;
    }
  }
  // Section 3.4.1: the scatter of m_i about K̂ is the temporal noise of e_i
  // (σ̄ of eq. 3.11 against the per-position relative variance), and the
  // figure's pixels lie on e_i = K̂ ẽ_i.
  const IlluminationCheck check = fpn.CheckIllumination(k_hat);
  double predicted_sd = 0;
  const double c4 = 1 - 1.0 / (4 * (n1 - 1));  // E[sample SD] / σ
  for (int y = W / 2; y < kSize - W / 2; ++y) {
    for (int x = W / 2; x < kSize - W / 2; ++x) {
      const size_t i = static_cast<size_t>(y) * kSize + x;
      // The scatter of m_i over positions: the flat frames' noise only (the
      // dark reference's error is common to all), less the share ẽ_i takes.
      GainFloorSums sums;
      for (const auto& light : card_light) sums.Add(truth.prnu_gain.data[i], light.data[i], dark_e.data[i], noise);
      const double nw = SameColourWindowCount(geometry, kSize, kSize, x, y, W);
      predicted_sd += c4 * std::sqrt(sums.flat_var / n1 * (1 - 1 / nw)) / n;
    }
  }
  EXPECT_NEAR(check.sigma_bar, predicted_sd, 0.03 * predicted_sd);
  EXPECT_GT(check.median_illumination_change, 0.1);
  ASSERT_EQ(check.weakest.e_dn.size(), static_cast<size_t>(n1));
  EXPECT_LT(check.strongest.sigma_m, check.sigma_bar);
  EXPECT_GT(check.weakest.sigma_m, check.sigma_bar);
  for (int c = 0; c < n1; ++c) {
    EXPECT_NEAR(check.strongest.e_dn[c], check.strongest.k_hat * check.strongest.e_tilde_dn[c],
                3 * check.strongest.sigma_m * check.strongest.e_dn[c] + 0.1);
  }
  std::printf("sigma_bar %.5f predicted %.5f; illumination change %.3f\n", check.sigma_bar, predicted_sd,
              check.median_illumination_change);
  const double rms = std::sqrt(err2 / n), floor = std::sqrt(floor2 / n);
  RecordProperty("rms_khat_minus_k", std::to_string(rms));
  RecordProperty("floor", std::to_string(floor));
  EXPECT_LT(rms, 1.5 * floor) << "rms " << rms << " floor " << floor;  // acceptance 1
  EXPECT_GT(rms, 0.9 * floor) << "rms " << rms << " floor " << floor;
  std::printf("RMS(K_hat - K) = %.5f, statistical floor %.5f, ratio %.3f (PRNU %.3f)\n", rms, floor, rms / floor,
              p.prnu_fraction);
}

TEST(HealeyKondepudy, CorrectionRemovesTheFixedPattern) {
  DetectorParams p;
  p.prnu_fraction = 0.01;
  p.hot_pixel_fraction = 0;
  const DetectorModel det(p);
  const double t = 0.1;
  DarkReferenceBuilder builder;
  uint64_t frame = 0;
  for (int k = 0; k < 32; ++k) builder.Add(det.ExposeDark(kSize, kSize, Request(t, frame++)));
  const DarkReference ref = builder.Finish();
  FpnEstimator fpn(ref);
  for (const Card& c : CardPositions(16, p.full_well_e, t)) {
    std::vector<Frame> frames;
    detector::FlatIllumination ill{c.rate_e_per_s, {1, 1, 1}, c.gradient_x, c.gradient_y, 0.0};
    for (int k = 0; k < 4; ++k) frames.push_back(detector::ExposeFlat(det, ill, kSize, kSize, Request(t, frame++)));
    fpn.AddConfiguration(frames);
  }
  const Image<float> k_hat = fpn.Finish();
  // An independent uniform flat averaged over 16 frames: its spatial spread
  // before correction is PRNU plus temporal; after, mostly temporal.
  detector::FlatIllumination uniform{p.full_well_e * 0.5 / t, {1, 1, 1}, 0, 0, 0};
  Image<double> before(kSize, kSize, 0.0), after(kSize, kSize, 0.0);
  for (int k = 0; k < 16; ++k) {
    const Frame f = detector::ExposeFlat(det, uniform, kSize, kSize, Request(t, frame++));
    const Image<float> c = CorrectFrame(f, ref, k_hat);
    for (size_t i = 0; i < c.data.size(); ++i) before.data[i] += (f.dn.data[i] - ref.dark_dn.data[i]) / 16, after.data[i] += c.data[i] / 16;
  }
  auto spread = [](const Image<double>& im) {
    double m = 0, v = 0;
    for (double x : im.data) m += x;
    m /= im.data.size();
    for (double x : im.data) v += (x - m) * (x - m);
    return std::sqrt(v / im.data.size());
  };
  const double g = p.SystemGainDnPerE(), mu_dn = g * p.full_well_e * 0.5;
  const double temporal = std::sqrt(g * mu_dn / 16);  // shot noise of the 16-frame mean, DN
  const double prnu = p.prnu_fraction * mu_dn;
  EXPECT_NEAR(spread(before), std::hypot(prnu, temporal), 0.05 * std::hypot(prnu, temporal));
  EXPECT_LT(spread(after), 1.25 * temporal);
  // The Table 3.1 analog (eq. 3.14, W = 19): every colour gets smoother.
  detector::FrameMetadata geometry;
  geometry.bayer = p.bayer;
  const auto table_before = WindowedVariation(before, geometry, 19), table_after = WindowedVariation(after, geometry, 19);
  ASSERT_EQ(table_before.size(), 3u);
  for (size_t c = 0; c < 3; ++c) {
    std::printf("%s: window variation %.2f -> %.2f DN (sd %.2f -> %.2f)\n", table_before[c].channel.c_str(),
                table_before[c].mean, table_after[c].mean, table_before[c].sd, table_after[c].sd);
    EXPECT_LT(table_after[c].mean, 0.85 * table_before[c].mean) << table_before[c].channel;
  }
  // Compact storage (section 3.5.1): one byte of dark, one of gain; the
  // rounding adds step/√12 of error.
  const CompactCalibration compact = Compact(ref, k_hat, 0.5, 1);
  EXPECT_EQ(compact.BytesPerPixel(), 2.0);
  double dark_err2 = 0, gain_err2 = 0;
  for (size_t i = 0; i < k_hat.data.size(); ++i) {
    dark_err2 += std::pow(compact.Dark(i) - ref.dark_dn.data[i], 2);
    gain_err2 += std::pow(compact.Gain(i) - k_hat.data[i], 2);
  }
  const double n = static_cast<double>(k_hat.data.size());
  EXPECT_NEAR(std::sqrt(dark_err2 / n), 0.5 / std::sqrt(12.0), 0.01);
  EXPECT_NEAR(std::sqrt(gain_err2 / n), 1.0 / 1024 / std::sqrt(12.0), 2e-5);
  EXPECT_TRUE(compact.dark_exceptions.empty());
  EXPECT_EQ(compact.gain_clipped, 0);
}

TEST(HealeyKondepudy, RejectsBadOptionsAndTooFewPositions) {
  const DetectorModel det(DetectorParams{});
  DarkReferenceBuilder builder;
  EXPECT_THROW(builder.Finish(), InputError);
  builder.Add(det.ExposeDark(32, 32, Request(0.1, 0)));
  builder.Add(det.ExposeDark(32, 32, Request(0.1, 1)));
  EXPECT_THROW(builder.Add(det.ExposeDark(16, 16, Request(0.1, 2))), InputError);
  EXPECT_THROW(builder.Add(det.ExposeDark(32, 32, Request(0.2, 3))), InputError);
  const DarkReference ref = builder.Finish();
  EXPECT_THROW(FpnEstimator(ref, {18, 3.0}), InputError);
  FpnEstimator fpn(ref);
  EXPECT_THROW(fpn.Finish(), InputError);
  // Flats that do not match the darks: exposure, Bayer phase, saturation.
  const detector::FlatIllumination card{2e4, {1, 1, 1}, 0, 0, 0};
  EXPECT_THROW(fpn.AddConfiguration({detector::ExposeFlat(det, card, 32, 32, Request(0.2, 4))}), InputError);
  ExposureRequest shifted = Request(0.1, 5);
  shifted.origin_x_px = 1;
  EXPECT_THROW(fpn.AddConfiguration({detector::ExposeFlat(det, card, 32, 32, shifted)}), InputError);
  const detector::FlatIllumination bright{1e6, {1, 1, 1}, 0, 0, 0};
  try {
    fpn.AddConfiguration({detector::ExposeFlat(det, bright, 32, 32, Request(0.1, 6))});
    ADD_FAILURE() << "saturated flat accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("saturated"), std::string::npos) << e.what();
  }
}

// A card that never moves: the illumination is the same at every position,
// so any fixed structure in it would pass for gain (section 3.4.1).
TEST(HealeyKondepudy, RejectsACardThatDoesNotMove) {
  DetectorParams p;
  p.hot_pixel_fraction = 0;
  const DetectorModel det(p);
  DarkReferenceBuilder builder;
  uint64_t frame = 0;
  for (int k = 0; k < 8; ++k) builder.Add(det.ExposeDark(64, 64, Request(0.1, frame++)));
  const DarkReference ref = builder.Finish();
  FpnEstimator still(ref), moving(ref);
  const detector::FlatIllumination card{p.full_well_e * 0.4 / 0.1, {1, 1, 1}, 0.2, 0.1, 0};
  for (int i = 0; i < 6; ++i) {
    still.AddConfiguration({detector::ExposeFlat(det, card, 64, 64, Request(0.1, frame++))});
    detector::FlatIllumination moved = card;
    moved.rate_e_per_s *= 1 + 0.1 * i;  // the card is lit differently after each move
    moving.AddConfiguration({detector::ExposeFlat(det, moved, 64, 64, Request(0.1, frame++))});
  }
  try {
    still.Finish();
    ADD_FAILURE() << "a card that did not move was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hardly changes"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(moving.Finish());
}

// The plane-integral box mean against the brute-force same-colour mean, on
// an odd-sized window with an odd origin, near and away from the edges.
TEST(SameColourBoxMean, EqualsBruteForce) {
  const int w = 37, h = 29, W = 7;
  Image<double> v(w, h);
  for (int y = 0; y < h; ++y) for (int x = 0; x < w; ++x) v.at(x, y) = std::sin(0.7 * x + 1.3 * y) + 0.01 * x * y;
  std::vector<uint8_t> mask(static_cast<size_t>(w) * h, 0);
  for (size_t i = 0; i < mask.size(); i += 11) mask[i] = 1;
  for (const auto bayer : {detector::BayerPattern::kGRBG, detector::BayerPattern::kMono}) {
    detector::FrameMetadata g;
    g.bayer = bayer, g.origin_x_px = 3, g.origin_y_px = 8;
    const Image<double> fast = SameColourBoxMean(v, g, W, 2);
    const Image<double> masked = SameColourBoxMean(v, g, W, 2, &mask);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const auto c = detector::ChannelAt(bayer, x + 3, y + 8);
        double s = 0, sm = 0;
        int n = 0, nm = 0;
        for (int q = std::max(0, y - W / 2); q <= std::min(h - 1, y + W / 2); ++q) {
          for (int p = std::max(0, x - W / 2); p <= std::min(w - 1, x + W / 2); ++p) {
            if (detector::ChannelAt(bayer, p + 3, q + 8) != c) continue;
            s += v.at(p, q), ++n;
            if (!mask[static_cast<size_t>(q) * w + p]) sm += v.at(p, q), ++nm;
          }
        }
        ASSERT_NEAR(fast.at(x, y), s / n, 1e-12) << x << "," << y;
        ASSERT_NEAR(masked.at(x, y), sm / nm, 1e-12) << x << "," << y;
        EXPECT_EQ(SameColourWindowCount(g, w, h, x, y, W), n);
      }
    }
  }
}

TEST(CorrectedFrame, IsTheCorrectionPlusTheBlackLevelInDn) {
  DetectorParams p;
  const DetectorModel det(p);
  DarkReferenceBuilder builder;
  for (int k = 0; k < 4; ++k) builder.Add(det.ExposeDark(16, 16, Request(0.1, k)));
  const DarkReference ref = builder.Finish();
  Image<float> k_hat(16, 16, 1.0f);
  k_hat.at(3, 5) = 1.25f;
  const Frame raw = det.ExposeDark(16, 16, Request(0.1, 9));
  const Frame out = CorrectedFrame(raw, ref, k_hat);
  const Image<float> c = CorrectFrame(raw, ref, k_hat);
  for (size_t i = 0; i < c.data.size(); ++i) {
    EXPECT_EQ(out.dn.data[i], static_cast<uint16_t>(std::nearbyint(c.data[i] + p.black_level_dn))) << i;
  }
  EXPECT_EQ(out.meta.exposure_s, raw.meta.exposure_s);
}

}  // namespace
}  // namespace starsim::calib
