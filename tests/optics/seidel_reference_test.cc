// SeidelPsf stamps against an independent Fourier-optics PSF of the same lens
// (tests/optics/fourier_reference.h): issue 21, acceptance 1 — ≤ 0.3% of the
// peak everywhere in the field, at any sub-pixel phase, per channel; the
// enclosed energy within 0.1% at every radius up to the stamp edge; the
// centroid within 1e-3 px.
//
// The CI test checks a few field points (centre, mid-field between table
// nodes, the corner) and phases. STARSIM_PSF_STUDY=1 scans the field densely
// and prints `study:` lines (docs/lens_model.md, "Accuracy").
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "optics/camera.h"
#include "optics/seidel.h"
#include "tests/optics/fourier_reference.h"

namespace starsim::optics {
namespace {

using starsim::testing::ReferenceIntensity;
using starsim::testing::ReferenceLens;

struct Comparison {
  double max_diff_of_peak = 0;  // max |stamp − reference| / reference peak
  double max_ee_diff = 0;       // max |EE_stamp(r) − EE_ref(r)|, r ≤ stamp half-width
  double centroid_dx = 0, centroid_dy = 0;  // same window
  double sum_stamp = 0, sum_ref = 0;
};

Comparison Compare(const PsfStamp& a, const PsfStamp& ref, double x, double y) {
  Comparison c;
  double peak = 0;
  for (double v : ref.fraction) peak = std::max(peak, v);
  double ma[3] = {0, 0, 0}, mr[3] = {0, 0, 0};
  // EE(r): the pixels whose centres lie within r of the chief ray.
  std::vector<std::pair<double, double>> ring;  // (radius, a − ref)
  for (int j = 0; j < a.height; ++j)
    for (int i = 0; i < a.width; ++i) {
      const size_t q = static_cast<size_t>(j) * a.width + i;
      const double fa = a.fraction[q], fr = ref.fraction[q];
      c.max_diff_of_peak = std::max(c.max_diff_of_peak, std::fabs(fa - fr) / peak);
      const double px = a.x0 + i + 0.5, py = a.y0 + j + 0.5;
      ma[0] += fa, ma[1] += fa * px, ma[2] += fa * py;
      mr[0] += fr, mr[1] += fr * px, mr[2] += fr * py;
      ring.push_back({std::hypot(px - x, py - y), fa - fr});
    }
  std::sort(ring.begin(), ring.end());
  const double r_max = 0.5 * std::min(a.width, a.height) - 1;
  double cum = 0;
  for (const auto& [r, d] : ring) {
    if (r > r_max) break;
    cum += d;
    c.max_ee_diff = std::max(c.max_ee_diff, std::fabs(cum));
  }
  c.centroid_dx = ma[1] / ma[0] - mr[1] / mr[0];
  c.centroid_dy = ma[2] / ma[0] - mr[2] / mr[0];
  c.sum_stamp = ma[0], c.sum_ref = mr[0];
  return c;
}

class SeidelReferenceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    lens_ = SeidelLens::ThesisPrototype();
    CameraParams p;
    p.distortion = DistortionWithSeidelW311(p, lens_.w.w311_m, "test");
    camera_ = new Camera(p);
    SeidelPsfOptions options;
    if (const char* nodes = std::getenv("STARSIM_PSF_NODES")) {
      std::sscanf(nodes, "%d,%d", &options.field_nodes, &options.azimuth_nodes);
    }
    if (const char* nodes = std::getenv("STARSIM_PSF_CORE")) {
      std::sscanf(nodes, "%d,%d,%d", &options.core_field_nodes, &options.core_azimuth_nodes, &options.core_half_px);
    }
    psf_ = new SeidelPsf(lens_, *camera_, QuantumEfficiency::Default(), options);
  }
  static void TearDownTestSuite() {
    delete psf_;
    delete camera_;
  }
  static ReferenceLens RefLens() {
    ReferenceLens r;
    r.w020_m = lens_.w.w020_m, r.w040_m = lens_.w.w040_m, r.w131_m = lens_.w.w131_m;
    r.w222_m = lens_.w.w222_m, r.w220_m = lens_.w.w220_m;
    r.f_number = camera_->f_number(), r.pitch_m = camera_->params().pitch_m;
    return r;
  }
  // A star at the ideal (paraxial) field point (h, azimuth) plus a sub-pixel
  // offset: its chief ray, the reference stamp and the comparison.
  static Comparison At(double h, double az_deg, double phase_x, double phase_y, int c, double b_v, int field_px,
                       double bin_nm, ReferenceIntensity* cache = nullptr) {
    const double corner = std::hypot(1296.0, 972.0), az = az_deg * M_PI / 180;
    const Eigen::Vector2d ideal(1296 + h * corner * std::cos(az), 972 + h * corner * std::sin(az));
    Eigen::Vector2d chief = camera_->distortion().DistortedFromIdeal(ideal);
    // Move the star so that the chief ray sits at the asked sub-pixel phase,
    // keeping the ideal point's displacement (a < 1 px change of H).
    const Eigen::Vector2d shift(std::floor(chief.x()) + phase_x - chief.x(), std::floor(chief.y()) + phase_y - chief.y());
    const Eigen::Vector2d ideal2 = camera_->distortion().IdealFromDistorted(chief + shift);
    chief += shift;
    const double h2 = (ideal2 - Eigen::Vector2d(1296, 972)).norm() / corner;
    const double az2 = std::atan2(ideal2.y() - 972, ideal2.x() - 1296);
    ReferenceIntensity local;
    if (!cache || cache->n == 0) {
      local = testing::PolychromaticIntensity(
          RefLens(), h2, az2, testing::Trimmed(testing::ChannelWavelengths(QuantumEfficiency::Default(), c, b_v, bin_nm), 1e-4),
          field_px);
      if (cache) *cache = local;
    }
    const ReferenceIntensity& in = cache ? *cache : local;
    const PsfStamp st = psf_->RenderStar(chief.x(), chief.y(), c, b_v);
    const PsfStamp ref = testing::ReferenceStamp(in, camera_->params().pitch_m, chief.x(), chief.y(), st);
    return Compare(st, ref, chief.x(), chief.y());
  }
  static SeidelLens lens_;
  static Camera* camera_;
  static SeidelPsf* psf_;
};
SeidelLens SeidelReferenceTest::lens_;
Camera* SeidelReferenceTest::camera_ = nullptr;
SeidelPsf* SeidelReferenceTest::psf_ = nullptr;

void Print(const char* tag, double h, double az, double px, double py, int c, double bv, const Comparison& r) {
  std::printf("%s H=%.3f az=%5.1f phase=(%.2f,%.2f) ch=%d bv=%.2f: max|d|/peak=%.5f  maxΔEE=%.5f  Δc=(%+.5f,%+.5f)  sum %.5f ref %.5f\n",
              tag, h, az, px, py, c, bv, r.max_diff_of_peak, r.max_ee_diff, r.centroid_dx, r.centroid_dy, r.sum_stamp,
              r.sum_ref);
}

TEST_F(SeidelReferenceTest, Study) {
  if (!std::getenv("STARSIM_PSF_STUDY")) GTEST_SKIP() << "set STARSIM_PSF_STUDY=1";
  const int field_px = std::atoi(std::getenv("STARSIM_PSF_STUDY"));
  const double bin_nm = std::getenv("STARSIM_PSF_BIN") ? std::atof(std::getenv("STARSIM_PSF_BIN")) : 10.0;
  const char* only_c = std::getenv("STARSIM_PSF_CH");
  const bool centre_only = std::getenv("STARSIM_PSF_CENTRE") != nullptr;
  std::vector<double> hs = {0.0, 0.1, 0.5, 0.9, 1.0};
  if (const char* hl = std::getenv("STARSIM_PSF_H")) {
    hs.clear();
    for (const char* p = hl; *p;) {
      char* end;
      hs.push_back(std::strtod(p, &end));
      p = *end ? end + 1 : end;
    }
  }
  std::vector<std::pair<double, double>> phases = {{0.5, 0.5}, {0.0, 0.0}, {0.25, 0.75}, {0.9, 0.1}};
  if (centre_only) phases.resize(1);
  if (const char* ph = std::getenv("STARSIM_PSF_PHASE")) {
    double px = 0, py = 0;
    std::sscanf(ph, "%lf,%lf", &px, &py);
    phases = {{px, py}};
  }
  for (double h : hs) {
    for (double az : {0.0, 11.25, 30.0}) {
      if (h == 0 && az > 0) continue;
      for (int c = 0; c < 3; ++c) {
        if (only_c && c != std::atoi(only_c)) continue;
        for (auto [px, py] : phases) {
          const Comparison r = At(h, az, px, py, c, 0.65, field_px > 1 ? field_px : 96, bin_nm);
          Print("study:", h, az, px, py, c, 0.65, r);
        }
      }
    }
  }
}

// Acceptance 1 at the field points where the old table was worst: the corner
// between azimuth nodes, mid-field between nodes, and the axis; each channel;
// a mid-sample phase (the hardest for the phase interpolation) and a pixel
// centre. Reference: 96-px field, 10-nm wavelength bins (converged to < 1e-4
// of the peak: 4-nm bins and a 256-px field change the result by less).
TEST_F(SeidelReferenceTest, StampsMatchTheFourierOpticsPsfToThreePerMilleOfThePeak) {
  struct Case {
    double h, az;
    int c;
    double px, py;
  };
  const Case cases[] = {{1.0, 11.25, 0, 0.25, 0.75}, {1.0, 30.0, 1, 0.9, 0.1}, {0.0, 0.0, 2, 0.25, 0.75},
                        {0.62, 33.0, 2, 0.5, 0.5},   {0.97, 40.0, 1, 0.25, 0.75}};
  for (const Case& k : cases) {
    const Comparison r = At(k.h, k.az, k.px, k.py, k.c, 0.65, 96, 10.0);
    Print("measured:", k.h, k.az, k.px, k.py, k.c, 0.65, r);
    EXPECT_LE(r.max_diff_of_peak, 0.003) << "H " << k.h << " az " << k.az << " channel " << k.c;
    EXPECT_LE(std::hypot(r.centroid_dx, r.centroid_dy), 1e-3) << "H " << k.h << " az " << k.az;
  }
}

// Enclosed energy needs the true halo: a 256-px reference field (its own rim
// taper is < 2.5% of the halo at 22 px, its folded light < 1e-4 in the window).
TEST_F(SeidelReferenceTest, EnclosedEnergyMatchesToOnePerMilleAtEveryRadius) {
  const Comparison corner = At(1.0, 20.0, 0.3, 0.6, 0, 0.65, 256, 20.0);
  Print("measured:", 1.0, 20.0, 0.3, 0.6, 0, 0.65, corner);
  EXPECT_LE(corner.max_ee_diff, 1e-3);
  EXPECT_NEAR(corner.sum_stamp, corner.sum_ref, 1e-3);
  EXPECT_LE(std::hypot(corner.centroid_dx, corner.centroid_dy), 1e-3);
}

}  // namespace
}  // namespace starsim::optics
