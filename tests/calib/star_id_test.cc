// Lost-in-space identification and attitude (calib/star_id.h) against truth:
// synthetic centroid lists from the embedded Hipparcos catalog at known
// attitudes, through the default camera (tests/calib/star_id_synthetic.h),
// with centroid noise, false stars, missing stars and a focal-length error
// between the true camera and the one the solver assumes. The file format
// checks corrupt, foreign and truncated databases; the NEES test checks the
// attitude covariance against the errors over 500 frames.
#include <cmath>
#include <cstdio>
#include <cstring>

#include <gtest/gtest.h>

#include "core/units.h"
#include "calib/star_id.h"
#include "core/errors.h"
#include "core/random.h"
#include "sim/attitude.h"
#include "sim/catalog.h"
#include "tests/calib/star_id_synthetic.h"

namespace starsim::calib {
namespace {

using testing::MakeCentroidList;
using testing::SynthListOptions;


const std::vector<StarIdCatalogStar>& Catalog() {
  static const std::vector<StarIdCatalogStar> c = testing::StarIdCatalog(sim::LoadEmbeddedCatalog());
  return c;
}

const StarIdDatabase& Database() {
  static const StarIdDatabase db =
      StarIdDatabase::Build(Catalog(), optics::CameraParams{}, StarIdDatabaseOptions{}, "Hipparcos V <= 8 (embedded)");
  return db;
}

struct Tally {
  int frames = 0, solved = 0, wrong = 0;
  double sum_cross2 = 0, sum_roll2 = 0;
};

// A wrong identification: solved with an attitude more than 0.1 deg off
// (a 1 % focal error biases by less than 0.03 deg; nominal errors are arcsec).
constexpr double kWrongRad = 0.1 * M_PI / 180;

Tally RunFrames(int frames, uint64_t seed, const SynthListOptions& o, double focal_scale) {
  optics::CameraParams true_params;
  true_params.focal_length_m *= focal_scale;
  const optics::Camera truth_camera(true_params), assumed{optics::CameraParams{}};
  const CounterRng rng(seed, Stream::kScenarioSampling);
  Tally t;
  for (int f = 0; f < frames; ++f) {
    DrawSequence d = rng.At(0, static_cast<uint64_t>(f), 0);
    const Eigen::Matrix3d truth = testing::UniformRotation(d);
    const auto list = MakeCentroidList(Catalog(), truth_camera, truth, o, d);
    const StarIdResult r = SolveLostInSpace(Database(), assumed, list.centroids);
    ++t.frames;
    if (!r.solved) continue;
    const Eigen::Vector3d e = AttitudeErrorRad(r.attitude.R_sensor_from_icrs, truth);
    if (e.norm() > kWrongRad) {
      ++t.wrong;
      continue;
    }
    ++t.solved;
    t.sum_cross2 += e.head<2>().squaredNorm();
    t.sum_roll2 += e.z() * e.z();
  }
  std::printf("%d frames: %d identified, %d wrong; RMS cross-boresight %.2f arcsec, roll %.2f arcsec\n", t.frames,
              t.solved, t.wrong, std::sqrt(t.sum_cross2 / std::max(1, t.solved) / 2) * kArcsecPerRad,
              std::sqrt(t.sum_roll2 / std::max(1, t.solved)) * kArcsecPerRad);
  return t;
}

TEST(StarIdDatabase, HasPatternsAndRoundTripsThroughItsFile) {
  const StarIdDatabase& db = Database();
  std::printf("database: %zu stars, %d pattern stars, %zu patterns, %zu bytes\n", db.stars().size(),
              db.pattern_star_count(), db.patterns().size(), db.Serialize().size());
  ASSERT_GT(db.patterns().size(), 1000u);
  const std::string bytes = db.Serialize();
  const StarIdDatabase back = StarIdDatabase::Parse(bytes, "memory");
  EXPECT_EQ(back.Serialize(), bytes);
  EXPECT_EQ(back.checksum(), db.checksum());
  EXPECT_EQ(back.catalog_name(), db.catalog_name());
}

TEST(StarIdDatabase, RejectsCorruptForeignTruncatedAndNewerFiles) {
  const std::string bytes = Database().Serialize();
  auto message = [](const std::string& b) {
    try {
      StarIdDatabase::Parse(b, "db.sid");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::string corrupt = bytes;
  corrupt[bytes.size() / 2] ^= 0x10;
  EXPECT_NE(message(corrupt).find("checksum"), std::string::npos);
  EXPECT_NE(message("SIMPLE  = T  a FITS file, not a database").find("wrong magic"), std::string::npos);
  EXPECT_NE(message(bytes.substr(0, bytes.size() - 7)).find("truncated"), std::string::npos);
  std::string newer = bytes;
  newer[8] = 99;  // version field
  EXPECT_NE(message(newer).find("version"), std::string::npos);
  EXPECT_NE(message(corrupt).find("db.sid"), std::string::npos);
}

TEST(StarIdDatabase, PatternRatiosSurviveRotationProjectionAndFocalScale) {
  // The key of a stored pattern, recomputed from its stars' pixels through a
  // camera 1 % longer than assumed, moves by < 1e-3 (gnomonic: atan(1.01 x)
  // / atan(x) varies by 2.4e-4 across a 15° field) - inside the 0.005 tolerance.
  const StarIdDatabase& db = Database();
  optics::CameraParams p;
  p.focal_length_m *= 1.01;
  const optics::Camera truth(p), assumed{optics::CameraParams{}};
  const CounterRng rng(5, Stream::kScenarioSampling);
  int checked = 0;
  for (size_t i = 0; i < db.patterns().size() && checked < 200; i += db.patterns().size() / 200 + 1) {
    const StarIdPattern& pat = db.patterns()[i];
    const Eigen::Vector3d* u[4];
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) u[k] = &db.stars()[pat.star[k]].u_icrs, c += *u[k];
    // An attitude that puts the pattern's mean direction on the boresight.
    DrawSequence d = rng.At(0, i, 0);
    const Eigen::Vector3d z = c.normalized(), x = z.cross(Eigen::Vector3d(d.Normal(), d.Normal(), d.Normal())).normalized();
    Eigen::Matrix3d R;
    R.row(0) = x.transpose(), R.row(1) = z.cross(x).transpose(), R.row(2) = z.transpose();
    Eigen::Vector3d w[4];
    const Eigen::Vector3d* wp[4];
    for (int k = 0; k < 4; ++k) {
      const auto px = truth.PixelFromSensorDirection(R * *u[k]);
      ASSERT_TRUE(px);
      w[k] = assumed.SensorDirectionFromPixel(*px), wp[k] = &w[k];
    }
    double e0[6], e1[6], r0[5], r1[5];
    PatternEdgesRad(u, e0), PatternEdgesRad(wp, e1);
    PatternRatios(e0, r0), PatternRatios(e1, r1);
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(r0[k], r1[k], 1e-3);
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(StarId, BinomialTailMatchesDirectSum) {
  // Small n: the direct sum of C(n, j) p^j q^(n-j).
  for (int n : {1, 5, 26}) {
    for (int k = 0; k <= n; ++k) {
      double direct = 0;
      for (int j = k; j <= n; ++j) direct += std::tgamma(n + 1.0) / std::tgamma(j + 1.0) / std::tgamma(n - j + 1.0) *
                                              std::pow(0.07, j) * std::pow(0.93, n - j);
      EXPECT_NEAR(Log10BinomialTail(n, k, 0.07), std::log10(direct), 1e-9) << n << " " << k;
    }
  }
}

TEST(StarId, RaDecRollFollowsTheSimulatorConvention) {
  for (double roll_deg : {0.0, 37.0, 180.0, 300.0}) {
    const sim::Attitude a = sim::Attitude::FromRaDecRoll(1.4627, -0.01745, roll_deg * M_PI / 180);
    double ra, dec, roll;
    RaDecRollFromRotation(a.R_sensor_from_icrs(), &ra, &dec, &roll);
    EXPECT_NEAR(ra, 1.4627, 1e-12);
    EXPECT_NEAR(dec, -0.01745, 1e-12);
    EXPECT_NEAR(roll, roll_deg * M_PI / 180, 1e-12);
  }
}

TEST(StarId, IdentifiesRandomAttitudesWithTheRightStars) {
  // 200 uniformly random attitudes: acceptance 1 asks >= 99.5 % of 1000 and
  // <= 0.1 % wrong; 200 frames at a true rate of 99.5 % miss more than 3 with
  // probability 1.9 %, so >= 197 is the test. Every solved frame's matched
  // IDs are checked against the truth.
  const optics::Camera camera{optics::CameraParams{}};
  const CounterRng rng(1, Stream::kScenarioSampling);
  int solved = 0, wrong_ids = 0, ids = 0;
  for (int f = 0; f < 200; ++f) {
    DrawSequence d = rng.At(0, static_cast<uint64_t>(f), 0);
    const Eigen::Matrix3d truth = testing::UniformRotation(d);
    const auto list = MakeCentroidList(Catalog(), camera, truth, SynthListOptions{}, d);
    const StarIdResult r = SolveLostInSpace(Database(), camera, list.centroids);
    if (!r.solved) continue;
    ++solved;
    for (const StarIdMatch& m : r.matches) ++ids, wrong_ids += list.truth_id[m.centroid] != m.catalog_id;
    EXPECT_LT(AttitudeErrorRad(r.attitude.R_sensor_from_icrs, truth).norm(), kWrongRad);
    EXPECT_LT(r.false_match_probability, 1e-6);
  }
  std::printf("200 frames: %d solved, %d of %d matched IDs wrong\n", solved, wrong_ids, ids);
  EXPECT_GE(solved, 197);
  // A wrong ID in refinement: a catalog star within 2 px of a neighbour's
  // centroid; allow 0.2 % (p ≈ 168 π 2² / 5 Mpx per star).
  EXPECT_LE(wrong_ids, ids / 500 + 1);
}

TEST(StarId, ToleratesFalseAndMissingStars) {
  SynthListOptions o;
  o.false_stars = 5, o.missing_fraction = 0.1;
  const Tally t = RunFrames(200, 2, o, 1.0);
  EXPECT_GE(t.solved, 193);  // acceptance 2: >= 98 %; P(> 7 misses | 98 %) = 5 %
  EXPECT_EQ(t.wrong, 0);
}

TEST(StarId, ToleratesAOnePercentFocalLengthError) {
  const Tally t = RunFrames(200, 3, SynthListOptions{}, 1.01);
  EXPECT_GE(t.solved, 184);  // acceptance 3: >= 95 %; P(> 16 misses | 95 %) = 4 %
  EXPECT_EQ(t.wrong, 0);
}

TEST(StarId, RandomDotsAreNotIdentified) {
  // No sky at all: 60 uniformly random centroids per frame. Any solution is a
  // false match; the Bonferroni bound promises <= 1e-6 per frame.
  const optics::Camera camera{optics::CameraParams{}};
  const CounterRng rng(4, Stream::kScenarioSampling);
  int solved = 0, hypotheses = 0;
  for (int f = 0; f < 30; ++f) {
    DrawSequence d = rng.At(0, static_cast<uint64_t>(f), 0);
    std::vector<StarIdCentroid> c(60);
    for (auto& s : c) s.x_px = d.Uniform() * 2592, s.y_px = d.Uniform() * 1944, s.flux = d.Uniform();
    const StarIdResult r = SolveLostInSpace(Database(), camera, c);
    solved += r.solved;
    hypotheses += r.hypotheses;
  }
  std::printf("random dots: %d of 30 solved, %d hypotheses verified\n", solved, hypotheses);
  EXPECT_EQ(solved, 0);
}

TEST(StarId, CovarianceIsConsistentOver500Frames) {
  // Acceptance 6: Σ NEES over the solved frames ~ χ²(3 n) when the covariance
  // is right; its 95 % interval by Wilson–Hilferty.
  const optics::Camera camera{optics::CameraParams{}};
  const CounterRng rng(6, Stream::kScenarioSampling);
  double nees_sum = 0;
  int n = 0;
  for (int f = 0; f < 500; ++f) {
    DrawSequence d = rng.At(0, static_cast<uint64_t>(f), 0);
    const Eigen::Matrix3d truth = testing::UniformRotation(d);
    const auto list = MakeCentroidList(Catalog(), camera, truth, SynthListOptions{}, d);
    const StarIdResult r = SolveLostInSpace(Database(), camera, list.centroids);
    if (!r.solved) continue;
    nees_sum += AttitudeNees(r.attitude, truth);
    ++n;
  }
  const double k = 3.0 * n;
  auto chi2 = [k](double z) { return k * std::pow(1 - 2 / (9 * k) + z * std::sqrt(2 / (9 * k)), 3); };
  const double mean = nees_sum / n, lo = chi2(-1.959964) / n, hi = chi2(1.959964) / n;
  std::printf("mean NEES %.3f over %d frames (95%% interval [%.3f, %.3f])\n", mean, n, lo, hi);
  EXPECT_GT(mean, lo);
  EXPECT_LT(mean, hi);
}

TEST(StarId, TrackingUsesThePriorAndFallsBackWhenItIsWrong) {
  const optics::Camera camera{optics::CameraParams{}};
  const CounterRng rng(7, Stream::kScenarioSampling);
  for (int f = 0; f < 20; ++f) {
    DrawSequence d = rng.At(0, static_cast<uint64_t>(f), 0);
    const Eigen::Matrix3d truth = testing::UniformRotation(d);
    const auto list = MakeCentroidList(Catalog(), camera, truth, SynthListOptions{}, d);
    // Prior 0.2 deg off about a random axis, σ 0.1 deg per axis.
    const Eigen::Vector3d axis = Eigen::Vector3d(d.Normal(), d.Normal(), d.Normal()).normalized();
    const Eigen::Matrix3d prior = Eigen::AngleAxisd(0.2 * M_PI / 180, axis).toRotationMatrix() * truth;
    const StarIdResult r = SolveTracking(Database(), camera, list.centroids, prior, 0.1 * M_PI / 180);
    ASSERT_TRUE(r.solved) << r.message;
    EXPECT_TRUE(r.tracking);
    EXPECT_FALSE(r.fell_back);
    EXPECT_LT(AttitudeErrorRad(r.attitude.R_sensor_from_icrs, truth).norm() * kArcsecPerRad, 30);
    // A prior 30 deg off does not verify; lost-in-space takes over.
    const Eigen::Matrix3d bad = Eigen::AngleAxisd(30 * M_PI / 180, axis).toRotationMatrix() * truth;
    const StarIdResult s = SolveTracking(Database(), camera, list.centroids, bad, 0.1 * M_PI / 180);
    EXPECT_TRUE(s.fell_back);
    if (s.solved) {
      EXPECT_LT(AttitudeErrorRad(s.attitude.R_sensor_from_icrs, truth).norm(), kWrongRad);
    }
  }
}

TEST(StarId, BadInputSaysNotSolved) {
  const optics::Camera camera{optics::CameraParams{}};
  StarIdResult r = SolveLostInSpace(Database(), camera, {});
  EXPECT_FALSE(r.solved);
  EXPECT_NE(r.message.find("no stars"), std::string::npos);
  std::vector<StarIdCentroid> three(3);
  for (int i = 0; i < 3; ++i) three[i].x_px = 100 + 300 * i, three[i].y_px = 500;
  r = SolveLostInSpace(Database(), camera, three);
  EXPECT_FALSE(r.solved);
  EXPECT_NE(r.message.find("too few"), std::string::npos);
  std::vector<StarIdCentroid> outside(10);  // all off the detector or NaN
  for (auto& c : outside) c.x_px = -50, c.y_px = std::nan("");
  EXPECT_NE(SolveLostInSpace(Database(), camera, outside).message.find("no stars"), std::string::npos);
  // A 16 mm lens against the 12 mm database.
  optics::CameraParams p;
  p.focal_length_m = 16e-3;
  const CounterRng rng(8, Stream::kScenarioSampling);
  DrawSequence d = rng.At(0, 0, 0);
  const auto list = MakeCentroidList(Catalog(), optics::Camera(p), testing::UniformRotation(d), SynthListOptions{}, d);
  r = SolveLostInSpace(Database(), optics::Camera(p), list.centroids);
  EXPECT_FALSE(r.solved);
  EXPECT_NE(r.message.find("camera mismatch"), std::string::npos);
}

}  // namespace
}  // namespace starsim::calib
