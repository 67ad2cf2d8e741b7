// The k·σ detector on synthetic frames, and bad input (issue 5).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "calib/centroid.h"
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
    if (r.stars.empty()) {
      EXPECT_FALSE(r.message.empty());
    }
    EXPECT_NEAR(r.noise_e, std::sqrt(12.2 + 25 + 1 / 12.0 / 0.25), 0.5);
  }
  std::printf("false detections in 10 noise frames of 1024^2: %d\n", false_total);
  EXPECT_LE(false_total, 2);
}

// A bright extended area (the Moon, a lit screen) is one component with
// thousands of noise maxima on its top. The saddle test must stay
// O(A log A): pairwise saddles took minutes on such a frame. Its noisy top
// must not shatter into many "stars" either.
TEST(Detection, BrightPlateauIsFastAndNotShattered) {
  SynthCamera cam = Camera(512);
  detector::Frame f = testing::MakeFrame(DefaultPsf(), cam, {}, 4, 0);
  CounterRng rng(5, Stream::kShotNoise);
  for (int y = 128; y < 384; ++y) {
    for (int x = 128; x < 384; ++x) {
      DrawSequence d = rng.At(0, 0, static_cast<uint64_t>(y) * 512 + x);
      const double e = 2000 + std::sqrt(2000.0) * d.Normal();
      f.dn.at(x, y) = static_cast<uint16_t>(std::min(4095.0, f.dn.at(x, y) + cam.gain_dn_per_e * e));
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const DetectionResult r = DetectStars(f, DetectionOptions{});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("bright plateau: %zu detections in %.3f s\n", r.stars.size(), seconds);
  EXPECT_LT(seconds, 5.0);  // 0.03 s here; the pairwise version ran for minutes
  EXPECT_LE(r.stars.size(), 4u);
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

// A sensor whose full well clips below the ADC maximum (the default camera:
// 4084 DN of 4095): a star clipped there must be flagged and its clipped
// pixels kept out of the fit (issue 26), though no pixel reaches 4095.
TEST(Detection, StarClippedBelowTheAdcMaximumIsFlaggedAndItsClippedPixelsAreNotFitted) {
  SynthCamera cam = Camera(64);
  cam.noise = false;
  const double x = 32.3, y = 31.6;
  detector::Frame f = testing::MakeFrame(DefaultPsf(), cam, {{x, y, testing::DefaultStarElectrons(-1.0)}}, 4, 0);
  const uint16_t clip_dn = 4084;
  int clipped = 0;
  for (uint16_t& v : f.dn.data) clipped += v >= clip_dn, v = std::min(v, clip_dn);
  ASSERT_GE(clipped, 4) << "the test star must saturate";
  f.meta.saturation_dn = clip_dn - 5.0;  // the lowest level of a full-well pixel, as DetectorModel writes it
  const DetectionResult r = DetectStars(f, DetectionOptions{});
  ASSERT_EQ(r.stars.size(), 1u);
  EXPECT_TRUE(r.stars[0].saturated);
  const Stamp st = ExtractStamp(f, r.stars[0].peak_x, r.stars[0].peak_y, StampOptions{});
  EXPECT_TRUE(st.saturated);
  int flagged = 0;
  for (const StampPixel& p : st.pixels) {
    flagged += p.saturated;
    if (p.signal_e * cam.gain_dn_per_e + cam.black_level_dn >= clip_dn - 0.5) EXPECT_TRUE(p.saturated);
  }
  EXPECT_GE(flagged, clipped);
  // Noise-free and the Gaussian model exact: fitted on the unclipped wings
  // alone the position is recovered; the clipped plateau would pull it.
  CentroidOptions co;
  co.method = CentroidMethod::kGaussMl;
  co.psf_sigma_px = testing::DefaultPsfShape()[1].sigma_x_px;
  const CentroidEstimate c = EstimateCentroid(st, co);
  ASSERT_TRUE(c.ok) << c.message;
  EXPECT_NEAR(c.x_px, x, 0.01);
  EXPECT_NEAR(c.y_px, y, 0.01);
}

// Detections within r_px of (x, y).
int DetectionsNear(const DetectionResult& r, double x, double y, double r_px) {
  int n = 0;
  for (const Detection& d : r.stars) n += std::hypot(d.x_px - x, d.y_px - y) < r_px;
  return n;
}

TEST(Detection, VeryRedStarOnARedPixelIsAStar) {
  // An M-type colour (R:G:B = 3 : 1 : 0.1) centred on an R pixel of the GRBG
  // mosaic: its peak stands ≈ 8× above the mean of its 8 (G and B)
  // neighbours, which an 8-neighbour warm-pixel test takes for a hot pixel;
  // its same-colour pixels 2 px away hold ≈ 0.9 of the peak.
  const SynthCamera cam = Camera(64);
  int found = 0;
  for (uint64_t t = 0; t < 20; ++t) {
    const auto g = testing::DefaultStarElectrons(5.5)[1];
    const SynthStar star{33.5, 32.5, {3.0 * g, g, 0.1 * g}};
    const DetectionResult r = DetectStars(testing::MakeFrame(DefaultPsf(), cam, {star}, 11, t), DetectionOptions{});
    found += DetectionsNear(r, star.x_px, star.y_px, 1.0) == 1 && r.stars.size() == 1;
    if (t == 0) {
      const Stamp st = ExtractStamp(testing::MakeFrame(DefaultPsf(), cam, {star}, 11, t), 33, 32, StampOptions{});
      EXPECT_EQ(st.bad_px, 0);  // its peak pixel is not left out of the stamp as a hot pixel
    }
  }
  EXPECT_EQ(found, 20);
}

TEST(Detection, HotPixelPairIsNotAStar) {
  // Two adjacent hot pixels pass the per-pixel test (each has a bright
  // neighbour); nothing lights their same-colour pixels 2 px away.
  const SynthCamera cam = Camera(64);
  for (uint64_t t = 0; t < 5; ++t) {
    detector::Frame f = testing::MakeFrame(DefaultPsf(), cam, {}, 4, t);
    f.dn.at(30, 31) = 1500;
    f.dn.at(31, 31) = 1200;
    f.dn.at(40, 20) = 900;  // and a diagonal (G–G) pair
    f.dn.at(41, 21) = 1000;
    EXPECT_TRUE(DetectStars(f, DetectionOptions{}).stars.empty()) << "trial " << t;
  }
}

TEST(Detection, FaintStarNextToAHotPixelIsFound) {
  // A full-well hot pixel 2 px from a faint star: the pixel is taken out of
  // the image the deblender sees, so the star is found as often as without it.
  const SynthCamera cam = Camera(64);
  const SynthStar star{32.4, 31.6, testing::DefaultStarElectrons(6.0)};
  CrbRequest q;
  q.x_px = star.x_px, q.y_px = star.y_px, q.star_e = star.star_e, q.background_e = cam.background_e;
  const double snr = CentroidCramerRao(DefaultPsf(), q).snr;
  int found = 0, found_clean = 0;
  for (uint64_t t = 0; t < 40; ++t) {
    detector::Frame f = testing::MakeFrame(DefaultPsf(), cam, {star}, 6, t);
    const DetectionResult clean = DetectStars(f, DetectionOptions{});
    found_clean += DetectionsNear(clean, star.x_px, star.y_px, 1.0) == 1 && clean.stars.size() == 1;
    f.dn.at(34, 30) = 4090;
    const DetectionResult r = DetectStars(f, DetectionOptions{});
    found += DetectionsNear(r, star.x_px, star.y_px, 1.0) == 1 && r.stars.size() == 1;
  }
  std::printf("SNR %.1f star: found %d of 40 next to the hot pixel, %d without it\n", snr, found, found_clean);
  EXPECT_GE(found, found_clean - 1);
  EXPECT_GE(found_clean, 36);
}

TEST(Detection, DeblendsPairsAndNeverSplitsOneStar) {
  // Two stars d px apart, 20 noise realisations each. Equal stars of SNR 22
  // at 4 px (3.5 σ of the PSF) and SNR 30 + 19 at 5 px are always two
  // detections; closer, the dip between them in the box image (≈ 15 % at
  // 3.5 px) competes with the noise: printed, not asserted (SNR 30 + 30 at
  // 3.5 px: 17 of 20; SNR 22 + 22: 7 of 20). A single bright star is never split.
  const SynthCamera cam = Camera(64);
  struct Case {
    double v_a, v_b, d;
    bool asserted;
  };
  for (const Case& k : {Case{4.5, 4.5, 3.5, false}, Case{5.0, 5.0, 3.5, false}, Case{5.0, 5.0, 4.0, true},
                        Case{4.5, 5.25, 4.5, false}, Case{4.5, 5.25, 5.0, true}}) {
    int split = 0;
    for (uint64_t t = 0; t < 20; ++t) {
      const SynthStar a{30.3, 31.2, testing::DefaultStarElectrons(k.v_a)};
      const SynthStar b{30.3 + 0.8 * k.d, 31.2 + 0.6 * k.d, testing::DefaultStarElectrons(k.v_b)};
      const DetectionResult r = DetectStars(testing::MakeFrame(DefaultPsf(), cam, {a, b}, 8, t), DetectionOptions{});
      split += r.stars.size() == 2 && DetectionsNear(r, a.x_px, a.y_px, 1.0) == 1 && DetectionsNear(r, b.x_px, b.y_px, 1.0) == 1;
    }
    CrbRequest qa;
    qa.x_px = 30.3, qa.y_px = 31.2, qa.star_e = testing::DefaultStarElectrons(k.v_a), qa.background_e = cam.background_e;
    CrbRequest qb = qa;
    qb.star_e = testing::DefaultStarElectrons(k.v_b);
    std::printf("SNR %.0f + %.0f, %.1f px apart: split in %d of 20\n", CentroidCramerRao(DefaultPsf(), qa).snr,
                CentroidCramerRao(DefaultPsf(), qb).snr, k.d, split);
    if (k.asserted) {
      EXPECT_GE(split, 19) << k.d << " px";
    }
  }
  int single = 0;
  for (uint64_t t = 0; t < 20; ++t) {
    const SynthStar a{32.37, 31.81, testing::DefaultStarElectrons(3.0)};
    single += DetectStars(testing::MakeFrame(DefaultPsf(), cam, {a}, 9, t), DetectionOptions{}).stars.size() == 1;
  }
  EXPECT_EQ(single, 20);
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
