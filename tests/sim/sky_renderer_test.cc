// The sky renderer against truth: positions, flux conservation, determinism.
#include "sim/sky_renderer.h"

#include <cmath>

#include <gtest/gtest.h>

#include "optics/seidel.h"
#include "core/spectrum.h"
#include "core/units.h"

namespace starsim::sim {
namespace {


class SkyRendererTest : public ::testing::Test {
 protected:
  SkyRendererTest()
      : catalog_(LoadEmbeddedCatalog()),
        index_(catalog_),
        camera_(optics::CameraParams{}),
        psf_({optics::BivariateNormal{1.3, 1.3, 0.0}, optics::BivariateNormal{1.2, 1.2, 0.0},
              optics::BivariateNormal{1.1, 1.1, 0.0}}),
        detector_(detector::DetectorParams{}.WithoutFixedPattern()),
        renderer_(catalog_, index_, camera_, psf_, detector_) {
    scene_.attitude = Attitude::FromRaDecRoll(83.8 * kRadPerDeg, -1.0 * kRadPerDeg, 180 * kRadPerDeg);
    scene_.exposure_s = 0.5;
  }

  Catalog catalog_;
  StarIndex index_;
  optics::Camera camera_;
  optics::GaussianPsf psf_;
  detector::DetectorModel detector_;
  SkyRenderer renderer_;
  SkyScene scene_;
};

TEST_F(SkyRendererTest, TruthPositionsAreTheClosedFormProjection) {
  const auto stars = renderer_.ProjectStars(scene_, 0.0);
  ASSERT_GT(stars.size(), 300u);
  const Eigen::Matrix3d& R = scene_.attitude.R_sensor_from_icrs();
  const double f_px = 12e-3 / 2.2e-6;
  for (const auto& t : stars) {
    const Eigen::Vector3d u = R * catalog_.stars[t.star_index].u_icrs;
    EXPECT_NEAR(t.x_px, 1296.0 + f_px * u.x() / u.z(), 1e-9);
    EXPECT_NEAR(t.y_px, 972.0 + f_px * u.y() / u.z(), 1e-9);
  }
  // Roll 180° shows north up: Betelgeuse (HIP 27989, δ = +7.4°) above Rigel (HIP 24436, δ = −8.2°),
  // and east left: Betelgeuse (α = 88.8°) left of Rigel (α = 78.6°).
  const StarTruth* betelgeuse = nullptr;
  const StarTruth* rigel = nullptr;
  for (const auto& t : stars) {
    if (catalog_.stars[t.star_index].id == 27989) betelgeuse = &t;
    if (catalog_.stars[t.star_index].id == 24436) rigel = &t;
  }
  ASSERT_TRUE(betelgeuse && rigel);
  EXPECT_LT(betelgeuse->y_px, rigel->y_px);
  EXPECT_LT(betelgeuse->x_px, rigel->x_px);
}

TEST_F(SkyRendererTest, ExpectedElectronsAreConserved) {
  scene_.sky_background_vmag_per_arcsec2 = std::numeric_limits<double>::infinity();
  const SkyFrame f = renderer_.Render(scene_, RenderRequest{});
  // Independent prediction: for every rendered star and channel, e_c times
  // the PSF mass that falls on that channel's pixels of the detector.
  double predicted = 0.0;
  for (const auto& t : renderer_.ProjectStars(scene_, psf_.SupportRadiusPx() + 1.0)) {
    for (int c = 0; c < 3; ++c) {
      const optics::PsfStamp st = psf_.Render(t.x_px, t.y_px, c);
      for (int j = 0; j < st.height; ++j) {
        for (int i = 0; i < st.width; ++i) {
          const int x = st.x0 + i, y = st.y0 + j;
          if (x < 0 || y < 0 || x >= 2592 || y >= 1944) continue;
          if (static_cast<int>(detector::ChannelAt(detector::BayerPattern::kGRBG, x, y)) != c) continue;
          predicted += t.expected_e[c] * st.fraction[j * st.width + i];
        }
      }
    }
  }
  double rendered = 0.0;
  for (float v : f.expected_star_e.data) rendered += v;
  EXPECT_NEAR(rendered, predicted, 1e-5 * predicted);  // float accumulation
  // Each star's whole flux: a lone bright star away from the edges sums to
  // its radiometric electrons, the Bayer weights 1/4 R, 1/2 G, 1/4 B.
  for (const auto& t : f.stars) {
    if (t.x_px < 20 || t.y_px < 20 || t.x_px > 2572 || t.y_px > 1924) continue;
    EXPECT_NEAR(t.enclosed_fraction, 1.0, 1e-4);
  }
  // The radiometry itself: V, B−V → e⁻ through the channel QE.
  const Star& s = catalog_.stars[f.stars[0].star_index];
  const auto rate = starsim::ElectronRatePerChannel(starsim::StarPhotonIrradiance(s.v_mag, s.b_v),
                                                   detector_.params().qe, M_PI * 9e-6, 0.85);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(f.stars[0].expected_e[c], 0.5 * rate[c], 1e-9 * rate[c]);
}

TEST_F(SkyRendererTest, BitIdenticalOnOneAndTwoThreads) {
  RenderRequest one;
  one.seed = 77;
  one.threads = 1;
  RenderRequest two = one;
  two.threads = 2;
  const SkyFrame a = renderer_.Render(scene_, one);
  const SkyFrame b = renderer_.Render(scene_, two);
  EXPECT_EQ(a.frame.dn.data, b.frame.dn.data);
  EXPECT_EQ(a.expected_e.data, b.expected_e.data);
  // Stamps are added in row bands, one per thread: any count gives the same bits.
  RenderRequest five = one;
  five.threads = 5;
  const SkyFrame c = renderer_.Render(scene_, five);
  EXPECT_EQ(c.expected_star_e.data, a.expected_star_e.data);
  EXPECT_EQ(c.frame.dn.data, a.frame.dn.data);
  ASSERT_EQ(c.stars.size(), a.stars.size());
  for (size_t i = 0; i < a.stars.size(); ++i) {
    EXPECT_EQ(c.stars[i].centroid_x_px, a.stars[i].centroid_x_px);
    EXPECT_EQ(c.stars[i].enclosed_fraction, a.stars[i].enclosed_fraction);
  }
  RenderRequest other = one;
  other.seed = 78;
  EXPECT_NE(renderer_.Render(scene_, other).frame.dn.data, a.frame.dn.data);
}

TEST_F(SkyRendererTest, WindowIsTheSamePixelsAsTheWholeFrame) {
  RenderRequest full;
  full.seed = 5;
  const SkyFrame whole = renderer_.Render(scene_, full);
  RenderRequest win = full;
  win.window = {1151, 1040, 37, 45};  // odd origin: the Bayer phase must follow
  const SkyFrame part = renderer_.Render(scene_, win);
  ASSERT_EQ(part.frame.width(), 37);
  EXPECT_EQ(part.frame.meta.origin_x_px, 1151);
  for (int y = 0; y < 45; ++y) {
    for (int x = 0; x < 37; ++x) {
      ASSERT_EQ(part.frame.dn.at(x, y), whole.frame.dn.at(x + 1151, y + 1040));
      ASSERT_EQ(part.expected_e.at(x, y), whole.expected_e.at(x + 1151, y + 1040));
    }
  }
}

// A star far from any other of V <= 8 (no neighbour within 40 px), for the motion tests.
const StarTruth* IsolatedBrightStar(const std::vector<StarTruth>& stars, const Catalog& catalog) {
  for (const auto& t : stars) {
    if (catalog.stars[t.star_index].v_mag > 4.0 || t.x_px < 300 || t.y_px < 300 || t.x_px > 2292 || t.y_px > 1644) continue;
    bool alone = true;
    for (const auto& o : stars) alone &= (&o == &t) || std::hypot(o.x_px - t.x_px, o.y_px - t.y_px) > 40.0;
    if (alone) return &t;
  }
  return nullptr;
}

double WindowSum(const Image<float>& img) {
  double s = 0;
  for (float v : img.data) s += v;
  return s;
}

// The motion tests use a monochrome sensor: with a colour mosaic, the share
// of a star's light that lands on its channel's pixels depends on the
// sub-pixel phase (by ~0.1% at σ = 1.2 px), which would hide the smear's own
// flux error.
class MonoSkyRendererTest : public SkyRendererTest {
 protected:
  MonoSkyRendererTest()
      : mono_(MonoParams()), renderer_(catalog_, index_, camera_, psf_, mono_) {}
  static detector::DetectorParams MonoParams() {
    detector::DetectorParams p = detector::DetectorParams{}.WithoutFixedPattern();
    p.bayer = detector::BayerPattern::kMono;
    return p;
  }
  detector::DetectorModel mono_;
  SkyRenderer renderer_;
};

TEST_F(MonoSkyRendererTest, SmearConservesFluxAndCentresOnTheReferenceAttitude) {
  const auto stars = renderer_.ProjectStars(scene_, 0.0);
  const StarTruth* star = IsolatedBrightStar(stars, catalog_);
  ASSERT_NE(star, nullptr);
  RenderRequest req;
  req.window = {static_cast<int>(star->x_px) - 32, static_cast<int>(star->y_px) - 32, 64, 64};
  const SkyFrame still = renderer_.Render(scene_, req);
  SkyScene moving = scene_;
  // 0.1°/s about the sensor y axis: the image moves along x by ω f = 9.5 px/s, 4.8 px in 0.5 s.
  moving.rate_sensor_rad_per_s = {0.0, 0.1 * kRadPerDeg, 0.0};
  const SkyFrame smeared = renderer_.Render(moving, req);
  // Flux: the same electrons, spread over more pixels (float sums of ~4000 terms: 1e-5).
  EXPECT_NEAR(WindowSum(smeared.expected_star_e) / WindowSum(still.expected_star_e), 1.0, 1e-5);
  double peak_still = 0, peak_smeared = 0;
  for (float v : still.expected_star_e.data) peak_still = std::max(peak_still, double(v));
  for (float v : smeared.expected_star_e.data) peak_smeared = std::max(peak_smeared, double(v));
  EXPECT_LT(peak_smeared, 0.7 * peak_still);  // a Gaussian of σ 1.2 px smeared over 4.8 px: 0.60 before pixelisation
  // Constant rate: the time-averaged image sits at the t_ref (mid-exposure)
  // position to second order in the angle (4.8 px path: < 0.01 px).
  const auto find = [&](const SkyFrame& f) {
    for (const auto& t : f.stars) if (t.star_index == star->star_index) return t;
    return StarTruth{};
  };
  const StarTruth a = find(still), b = find(smeared);
  EXPECT_NEAR(b.centroid_x_px, a.centroid_x_px, 0.01);
  EXPECT_NEAR(b.centroid_y_px, a.centroid_y_px, 0.01);
  // The light is spread along x over the path: second moment grows by L²/12.
  double sxx_a = 0, sxx_b = 0, wa = 0, wb = 0;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const double px = req.window.x0_px + x + 0.5;
      wa += still.expected_star_e.at(x, y), sxx_a += still.expected_star_e.at(x, y) * std::pow(px - a.centroid_x_px, 2);
      wb += smeared.expected_star_e.at(x, y), sxx_b += smeared.expected_star_e.at(x, y) * std::pow(px - b.centroid_x_px, 2);
    }
  }
  const double path_px = 0.1 * kRadPerDeg * 0.5 * camera_.focal_length_px();
  EXPECT_NEAR(sxx_b / wb - sxx_a / wa, path_px * path_px / 12.0, 0.02 * path_px * path_px / 12.0);
}

TEST_F(MonoSkyRendererTest, RollingShutterShiftsEachRowByItsExposureTime) {
  const auto stars = renderer_.ProjectStars(scene_, 0.0);
  const StarTruth* star = IsolatedBrightStar(stars, catalog_);
  ASSERT_NE(star, nullptr);
  RenderRequest req;
  req.window = {static_cast<int>(star->x_px) - 32, static_cast<int>(star->y_px) - 32, 64, 64};
  SkyScene scene = scene_;
  scene.exposure_s = 0.01;  // a short exposure: little smear, the row delay dominates
  scene.rate_sensor_rad_per_s = {0.0, 0.5 * kRadPerDeg, 0.0};
  const SkyFrame global = renderer_.Render(scene, req);
  scene.line_time_s = 50e-6;
  const SkyFrame rolling = renderer_.Render(scene, req);
  StarTruth g, r;
  for (const auto& t : global.stars) if (t.star_index == star->star_index) g = t;
  for (const auto& t : rolling.stars) if (t.star_index == star->star_index) r = t;
  // Row y opens y·line_time late: the star's rows see it where the rotation
  // has taken it by then (the camera's own projection, off-axis terms included).
  const Eigen::Vector3d u = scene.attitude.R_sensor_from_icrs() * catalog_.stars[star->star_index].u_icrs;
  const double delay_s = g.centroid_y_px * 50e-6;
  const Eigen::Vector3d u_late = Eigen::AngleAxisd(0.5 * kRadPerDeg * delay_s, Eigen::Vector3d::UnitY()) * u;
  const Eigen::Vector2d shift = *camera_.PixelFromSensorDirection(u_late) - *camera_.PixelFromSensorDirection(u);
  ASSERT_GT(shift.x(), 3.0);  // 0.5°/s over ~75 ms at row ~1500
  // The rows of the stamp span ±3σ of delay around the centre row: second order, < 0.01 px.
  EXPECT_NEAR(r.centroid_x_px - g.centroid_x_px, shift.x(), 0.01);
  EXPECT_NEAR(r.centroid_y_px - g.centroid_y_px, shift.y(), 0.01);
  EXPECT_NEAR(WindowSum(rolling.expected_star_e) / WindowSum(global.expected_star_e), 1.0, 1e-5);
}

TEST_F(SkyRendererTest, StampWindowsAreThePixelsOfTheWholeFrameWithEverything) {
  SkyScene scene = scene_;
  scene.rate_sensor_rad_per_s = {0.02 * kRadPerDeg, -0.03 * kRadPerDeg, 0.05 * kRadPerDeg};
  scene.line_time_s = 20e-6;
  scene.star_flux_scale = [](int i) { return i % 7 == 0 ? 0.0 : i % 5 == 0 ? 0.4 : 1.0; };
  ExtraSource planet;
  planet.u_icrs = scene.attitude.R_sensor_from_icrs().transpose() * camera_.SensorDirectionFromPixel({1200.3, 900.7});
  planet.v_mag = 1.0;
  scene.extra_sources.push_back(planet);
  scene.pixel_hits.push_back({1210, 905, 3000.0});
  RenderRequest req;
  req.seed = 9;
  req.trial = 4;
  const SkyFrame whole = renderer_.Render(scene, req);
  ASSERT_EQ(whole.extra_sources.size(), 1u);
  EXPECT_NEAR(whole.extra_sources[0].x_px, 1200.3, 1e-6);
  const std::vector<Window> windows = {{1180, 880, 48, 48}, {100, 200, 24, 24}, {1296, 972, 30, 20}};
  const auto parts = renderer_.RenderWindows(scene, req, windows);
  ASSERT_EQ(parts.size(), windows.size());
  for (size_t k = 0; k < windows.size(); ++k) {
    const Window& w = windows[k];
    for (int y = 0; y < w.height_px; ++y)
      for (int x = 0; x < w.width_px; ++x) {
        ASSERT_EQ(parts[k].frame.dn.at(x, y), whole.frame.dn.at(x + w.x0_px, y + w.y0_px)) << k;
        ASSERT_EQ(parts[k].expected_e.at(x, y), whole.expected_e.at(x + w.x0_px, y + w.y0_px)) << k;
      }
  }
  // The hit pixel carries its electrons (the planet's light is also there).
  EXPECT_GT(whole.expected_e.at(1210, 905) - whole.expected_star_e.at(1210, 905), 2999.0);
  // A missing star has no light and is listed with flux scale 0.
  for (const auto& t : whole.stars) {
    if (t.star_index % 7 == 0) {
      EXPECT_EQ(t.expected_e[1], 0.0);
    }
  }
}

TEST_F(SkyRendererTest, NoiseAroundAStarIsPoissonPlusRead) {
  // Over many frames, one pixel's DN has mean g μ + b and variance
  // g² (μ + σ_r²) + 1/12, μ the expected electrons (light + dark).
  RenderRequest req;
  req.window = {1260, 980, 24, 24};
  const SkyFrame first = renderer_.Render(scene_, req);
  const int n_frames = 400;
  Image<double> sum(24, 24, 0.0), sum2(24, 24, 0.0);
  for (int k = 0; k < n_frames; ++k) {
    req.frame = static_cast<uint64_t>(k);
    const SkyFrame f = renderer_.Render(scene_, req);
    for (int i = 0; i < 24 * 24; ++i) {
      sum.data[i] += f.frame.dn.data[i];
      sum2.data[i] += static_cast<double>(f.frame.dn.data[i]) * f.frame.dn.data[i];
    }
  }
  const auto& p = detector_.params();
  int outliers = 0;
  for (int i = 0; i < 24 * 24; ++i) {
    const double mu = first.expected_e.data[i];
    if (p.black_level_dn + p.gain_dn_per_e * mu > 4000) continue;  // clipped
    const double mean = sum.data[i] / n_frames;
    const double var_dn = p.gain_dn_per_e * p.gain_dn_per_e * (mu + p.read_noise_e * p.read_noise_e) + 1.0 / 12.0;
    if (std::fabs(mean - (p.black_level_dn + p.gain_dn_per_e * mu)) > 3.0 * std::sqrt(var_dn / n_frames)) ++outliers;
  }
  // 3σ: 0.27% of 576 pixels expected outside (≈1.6); 8 would be a 5σ excess.
  EXPECT_LE(outliers, 8);
}


// The Seidel lens through the renderer: the truth's three positions. Pinhole
// → chief ray moves by W311's 2 F# W311 H³ (as the camera's Brown–Conrady k1);
// the rendered light's centroid moves on by coma's 2 F# W131 H.
TEST(SkyRendererSeidel, TruthHoldsPinholeChiefRayAndCentroid) {
  const Catalog catalog = LoadEmbeddedCatalog();
  const StarIndex index(catalog);
  optics::SeidelLens lens;
  lens.w.w020_m = 0.45e-6;
  lens.w.w131_m = 0.3e-6;
  lens.w.w311_m = -4.5e-6;
  optics::CameraParams cp;
  cp.distortion = optics::DistortionWithSeidelW311(cp, lens.w.w311_m, "test");
  const optics::Camera camera(cp);
  const detector::DetectorModel det(detector::DetectorParams{});
  optics::SeidelPsfOptions one_thread;
  one_thread.threads = 1;
  const optics::SeidelPsf psf(lens, camera, det.params().qe, one_thread);
  const SkyRenderer renderer(catalog, index, camera, psf, det);
  SkyScene scene;
  scene.attitude = Attitude::FromRaDecRoll(83.8 * kRadPerDeg, -1.0 * kRadPerDeg, 180 * kRadPerDeg);
  scene.exposure_s = 0.5;
  const SkyFrame f = renderer.Render(scene, RenderRequest{});
  ASSERT_GT(f.stars.size(), 300u);
  const double corner_px = std::hypot(1296.0, 972.0), f_number = 2.0, pitch = 2.2e-6;
  int checked = 0;
  for (const auto& t : f.stars) {
    const double rx = t.ideal_x_px - 1296.0, ry = t.ideal_y_px - 972.0, r = std::hypot(rx, ry);
    if (r < 100) continue;
    const double ux = rx / r, uy = ry / r, h = r / corner_px;
    const double distortion_px = 2 * f_number * lens.w.w311_m * h * h * h / pitch;
    EXPECT_NEAR(t.x_px - t.ideal_x_px, distortion_px * ux, 1e-6);
    EXPECT_NEAR(t.y_px - t.ideal_y_px, distortion_px * uy, 1e-6);
    // Coma at the chief ray's field height; the light outside the stamp
    // windows (≤ 0.2% at ≳ 20 px) bounds the centroid's error.
    const double hc = psf.FieldHeight(t.x_px, t.y_px);
    const double coma_px = 2 * f_number * lens.w.w131_m * hc / pitch;
    const double bound = 0.002 * psf.info().window_half_px[0];
    EXPECT_NEAR(t.centroid_x_px - t.x_px, coma_px * ux, bound);
    EXPECT_NEAR(t.centroid_y_px - t.y_px, coma_px * uy, bound);
    ++checked;
  }
  EXPECT_GT(checked, 300);
  // The table is the same on any thread count, so the frame is too.
  optics::SeidelPsfOptions two_threads;
  two_threads.threads = 2;
  const optics::SeidelPsf psf2(lens, camera, det.params().qe, two_threads);
  const SkyRenderer renderer2(catalog, index, camera, psf2, det);
  RenderRequest req;
  req.threads = 2;
  EXPECT_EQ(renderer2.Render(scene, req).frame.dn.data, f.frame.dn.data);
}

}  // namespace
}  // namespace starsim::sim
