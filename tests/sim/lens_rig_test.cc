// The lens-survey rig (sim/lens_rig.h) against analytic truth: the scan
// pattern of section 4.4, the platform's joint noise, the chief ray of an
// ideal lens (f tan θ) and of W311 (Δr = 2 F# W311 H³), the energy centroid
// of coma (exactly the mean wavefront slope: 2 F# W131 H outward), the
// defocus of the tilted detector, photon conservation and reproducibility.
#include "sim/lens_rig.h"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "core/errors.h"

namespace starsim::sim {
namespace {

LensRigConfig Ideal() {
  LensRigConfig c;
  c.truth = {};
  c.truth.lx_m = c.truth.ly_m = c.truth.phi_rad = c.truth.theta_rad = c.truth.psi_rad = 0;
  c.truth.ix_m = c.truth.iy_m = 0;
  c.truth.iz_m = -14.4e-6;
  c.lens.w = {};
  c.platform_noise_rad = 0;
  return c;
}

TEST(LensRig, ScanPatternOfTheThesis) {
  const LensRig rig{LensRigConfig{}};
  EXPECT_EQ(rig.ImageCount(), 756);  // 21 rings x 36 rolls
  const LensRigJoints first = rig.Commanded(0), last = rig.Commanded(755), next = rig.Commanded(1);
  EXPECT_NEAR(first.pitch_rad, 0.5 * M_PI / 180, 1e-15);
  EXPECT_NEAR(last.pitch_rad, 15.0 * M_PI / 180, 1e-15);
  EXPECT_NEAR(next.roll_rad - first.roll_rad, 2 * M_PI / 36, 1e-15);
  EXPECT_EQ(first.yaw_rad, 0.0);
}

// 756 × 3 joint errors: the sample standard deviation is within 4 standard
// errors (σ / √(2N)) of 0.002°, the mean within 4 σ / √N of zero.
TEST(LensRig, JointNoiseIsTheSpecifiedGaussian) {
  LensRigConfig c;
  c.lens.w = {};  // fast: the PSF does not matter here
  const LensRig rig(c);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int i = 0; i < rig.ImageCount(); ++i) {
    const LensRigImage img = rig.Render(i);
    for (double d : {img.actual.roll_rad - img.commanded.roll_rad, img.actual.pitch_rad - img.commanded.pitch_rad,
                     img.actual.yaw_rad - img.commanded.yaw_rad}) {
      sum += d, sum2 += d * d, ++n;
    }
    if (i > 300) break;
  }
  const double sigma = c.platform_noise_rad, sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_LT(std::fabs(sum / n), 4 * sigma / std::sqrt(n));
  EXPECT_NEAR(sd, sigma, 4 * sigma / std::sqrt(2.0 * n));
}

TEST(LensRig, ChiefRayOfIdealAndDistortedLens) {
  LensRigConfig c = Ideal();
  c.rings = 3, c.rolls = 4, c.off_axis_min_deg = 2, c.off_axis_max_deg = 10;
  {
    const LensRig rig(c);
    const LensRigImage img = rig.Render(9);  // ring 2 (10°), roll 90°
    const double r_px = c.focal_length_m * std::tan(10.0 * M_PI / 180) / c.pitch_m;
    const double scale = 1 + c.truth.iz_m / c.focal_length_m;  // the detector sits I_z from the focal plane
    EXPECT_NEAR(std::hypot(img.chief_x_px - 1296, img.chief_y_px - 972), r_px * scale, 1e-6);
    EXPECT_NEAR(img.w020_m, 14.4e-6 / (8 * 4), 1e-15);  // W020 = −I_z / (8 F#²), the whole field
  }
  c.lens.w.w311_m = -4.5e-6;
  c.truth.iz_m = 0;
  const LensRig rig(c);
  const LensRigImage img = rig.Render(9);
  const double ideal_m = c.focal_length_m * std::tan(10.0 * M_PI / 180);
  const double h = ideal_m / (0.5 * std::hypot(2592, 1944) * c.pitch_m);
  const double expect_px = (ideal_m + 2 * c.f_number * c.lens.w.w311_m * h * h * h) / c.pitch_m;
  EXPECT_NEAR(std::hypot(img.chief_x_px - 1296, img.chief_y_px - 972), expect_px, 1e-6);
  EXPECT_NEAR(img.h, h, 1e-12);
}

// Fourier optics: the PSF's first moment is the pupil-averaged ray error
// 2 F# <∇W>; for coma ρ³ cos φ that is 2 F# W131 H outward (any wavelength).
// A grid of n samples holds the halo (intensity ∝ r⁻³) to ±n/2s px, so the
// moment misses a part ∝ 1/n (2.7 % at the default n = 120, 0.01 px):
// Richardson's 2 m(2n) − m(n) from n = 240, 480 must hit the analytic shift.
TEST(LensRig, ComaMovesTheEnergyCentroidBy2FW131H) {
  LensRigConfig c = Ideal();
  c.lens.w.w131_m = 0.3e-6;
  c.rings = 1, c.rolls = 8, c.off_axis_min_deg = c.off_axis_max_deg = 12;
  for (int i : {0, 3}) {
    double shift[2], across[2], expect = 0;
    for (int k = 0; k < 2; ++k) {
      c.grid_n = 240 << k;
      const LensRigImage img = LensRig(c).Render(i);
      const double rx = std::cos(img.azimuth_rad), ry = std::sin(img.azimuth_rad);
      const double dx = img.centroid_x_px - img.chief_x_px, dy = img.centroid_y_px - img.chief_y_px;
      shift[k] = dx * rx + dy * ry, across[k] = -dx * ry + dy * rx;
      expect = 2 * c.f_number * c.lens.w.w131_m * img.h / c.pitch_m;
    }
    EXPECT_NEAR(2 * shift[1] - shift[0], expect, 0.005 * expect) << i;
    EXPECT_LT(shift[0], expect);  // the truncated halo only removes outward light
    EXPECT_NEAR(across[1], 0.0, 1e-3 * expect);
  }
}

// A tilt Θ about y puts the detector u sin Θ nearer the lens at in-plane x = u:
// W020 = u sin Θ / (8 F#²), exactly.
TEST(LensRig, DetectorTiltGivesLinearDefocus) {
  LensRigConfig c = Ideal();
  c.truth.iz_m = 0;
  c.truth.theta_rad = 0.1 * M_PI / 180;
  c.rings = 1, c.rolls = 4, c.off_axis_min_deg = c.off_axis_max_deg = 8;
  const LensRig rig(c);
  for (int i = 0; i < 4; ++i) {
    const LensRigImage img = rig.Render(i);
    const double x_m = (img.chief_x_px - 1296) * c.pitch_m;
    EXPECT_NEAR(img.w020_m, x_m * std::sin(c.truth.theta_rad) / 32, 1e-9 * std::fabs(x_m * c.truth.theta_rad / 32) + 1e-18) << i;
  }
}

// The spot's electrons: the frame's excess over black level and dark current
// is the green-equivalent flux times the channel shares, within shot noise.
TEST(LensRig, ElectronsAreConserved) {
  LensRigConfig c;
  c.rings = 1, c.rolls = 1, c.off_axis_min_deg = c.off_axis_max_deg = 3;
  const LensRig rig(c);
  const LensRigImage img = rig.Render(0);
  double e = 0;
  for (uint16_t v : img.frame.dn.data) e += (v - img.frame.meta.black_level_dn) / img.frame.meta.gain_dn_per_e;
  // Expected: Σ_c (pixels of c / all pixels ≈ share) ... the mosaic samples each channel's PSF at its pixels:
  // for a PSF much wider than a pixel, a channel with a fraction f_c of the pixels collects f_c of its light.
  const auto& w = rig.node_weight();
  const double share = 0.25 * std::accumulate(w[0].begin(), w[0].end(), 0.0) + 0.5 * std::accumulate(w[1].begin(), w[1].end(), 0.0) +
                       0.25 * std::accumulate(w[2].begin(), w[2].end(), 0.0);
  const double expect = c.source_green_e * share;
  const double dark = c.detector.dark_current_e_per_s * c.exposure_s * static_cast<double>(img.frame.dn.data.size());
  // Shot noise √N plus read noise over the window; a 3 % allowance for the mosaic sampling of a ~2 px PSF.
  const double tol = 4 * std::sqrt(expect + dark + static_cast<double>(img.frame.dn.data.size()) * 4.0) + 0.03 * expect;
  EXPECT_NEAR(e - dark, expect, tol);
}

TEST(LensRig, ReproducibleOnAnyThreadCount) {
  LensRigConfig c;
  c.rings = 2, c.rolls = 3;
  c.threads = 1;
  const auto a = LensRig(c).RenderAll();
  c.threads = 2;
  const auto b = LensRig(c).RenderAll();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].frame.dn.data, b[i].frame.dn.data);
}

TEST(LensRig, RejectsBadConfiguration) {
  LensRigConfig c;
  c.samples_per_pixel = 2;  // Q = 0.4 µm × 2 / 1.1 µm < 2
  EXPECT_THROW(ValidateLensRigConfig(c, "test.yaml"), InputError);
  c = LensRigConfig{};
  c.off_axis_max_deg = 0.1;
  try {
    ValidateLensRigConfig(c, "test.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scan.off_axis_max_deg"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace starsim::sim
