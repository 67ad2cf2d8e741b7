// Radiometry of the lab renderer (sim/lab_render.h) against analytic
// irradiance (issue 6, acceptance 2), power conservation through the screen
// door, and thread-count invariance.
#include "sim/lab_render.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/units.h"
#include "detector/bayer.h"

namespace starsim::sim {
namespace {


// A quarter-resolution sensor (4× pitch, same field) keeps the test fast.
LabRigParams SmallRig(bool tilted) {
  LabRigParams r;
  r.sensor.camera.width_px = 648;
  r.sensor.camera.height_px = 486;
  r.sensor.camera.pitch_m = 8.8e-6;
  r.sensor.position_m = Eigen::Vector3d(0.1, 0.0, 0.0);
  r.sensor.theta_rad = -std::atan(0.1 / 1.5);  // looks at the screen centre
  if (tilted) {
    r.screen.tilt_x_rad = 4.0 * kRadPerDeg;
    r.screen.tilt_y_rad = -6.0 * kRadPerDeg;
    r.sensor.phi_rad = 1.0 * kRadPerDeg;
    r.sensor.psi_rad = 2.0 * kRadPerDeg;
    r.sensor.focus_distance_m = 1.2;  // defocused: the blur spans pixels
  }
  return r;
}

// Irradiance of a Lambertian disc of radiance L, radius a, at distance v, on
// a parallel plane at lateral offset h (the exact solid-angle integral).
double DiscIrradiance(double radiance, double a, double v, double h) {
  const double s = v * v + h * h;
  return 0.5 * M_PI * radiance * (1.0 - (s - a * a) / std::sqrt((s + a * a) * (s + a * a) - 4.0 * h * h * a * a));
}

// Screen point seen along the sensor's chief ray of pixel (x, y).
Eigen::Vector3d ChiefRayHit(const LabRig& rig, double x, double y) {
  const Eigen::Vector3d d = rig.R_projector_from_sensor() * rig.camera().SensorDirectionFromPixel({x, y});
  const Eigen::Vector3d s = rig.params().sensor.position_m, n = rig.screen_normal();
  const double t = n.dot(Eigen::Vector3d(0, 0, rig.params().screen.distance_m) - s) / n.dot(d);
  return s + t * d;
}

// Pixels whose chief ray lands at least `margin` LCD pixels inside the lit frame.
template <typename F>
void ForInteriorPixels(const LabRig& rig, int stride, double margin, F f) {
  const auto& cam = rig.camera().params();
  for (int y = 0; y < cam.height_px; y += stride) {
    for (int x = 0; x < cam.width_px; x += stride) {
      const auto lcd = rig.LcdFromProjectorDirection(ChiefRayHit(rig, x + 0.5, y + 0.5));
      if (!lcd || lcd->x() < margin || lcd->y() < margin || lcd->x() > 1024 - margin || lcd->y() > 768 - margin) continue;
      f(x, y);
    }
  }
}

TEST(LabRender, UniformFrameMatchesClosedFormIrradiance) {
  // Perpendicular screen, white frame: the screen radiance is uniform,
  // L = ρ P f² / (π a_P D²) (docs/lab.md), and a pixel at image height h
  // receives τ × the disc irradiance of the aperture. Float rendering: ≈ 1e-7.
  const LabRigParams params = SmallRig(false);
  const LabRig rig(params);
  const detector::DetectorParams det;
  const LabRenderer renderer(rig, det);
  LabRenderRequest req;
  req.exposure_s = 1e-3;
  const Image<float> e = renderer.RenderElectrons(Image<float>(1024, 768, 1.0f), req);
  const auto& p = params.projector;
  const double radiance = params.screen.reflectance * p.white_power_w / (1024.0 * 768.0) * p.focal_length_m *
                          p.focal_length_m / (p.pitch_m * p.pitch_m * M_PI * 1.5 * 1.5);
  const auto& cam = params.sensor.camera;
  const Eigen::Vector2d c = rig.camera().principal_point_px();
  double worst = 0.0, sum = 0.0;
  int count = 0;
  ForInteriorPixels(rig, 7, 20.0, [&](int x, int y) {
    const double h = (Eigen::Vector2d(x + 0.5, y + 0.5) - c).norm() * cam.pitch_m;
    const double irradiance = cam.optics_transmission * DiscIrradiance(radiance, 0.5 * cam.aperture_diameter_m,
                                                                       cam.focal_length_m, h);
    const int ch = static_cast<int>(detector::ChannelAt(det.bayer, x, y));
    const double expected = irradiance * cam.pitch_m * cam.pitch_m * req.exposure_s * renderer.electrons_per_joule()[ch];
    const double rel = e.at(x, y) / expected - 1.0;
    worst = std::max(worst, std::fabs(rel));
    sum += rel;
    ++count;
  });
  std::printf("uniform frame: %d pixels, worst relative error %.3g, mean %.3g\n", count, worst, sum / count);
  ASSERT_GT(count, 1000);
  EXPECT_LT(worst, 0.01);  // issue 6, acceptance 2
}

TEST(LabRender, TiltedDefocusedRigMatchesQuadrature) {
  // Keystoned, defocused rig with a mid-grey frame: the renderer against a
  // Gauss–Legendre quadrature over the aperture of the analytic radiance
  // (ray–plane intersection in double, no Embree, no sampling).
  const LabRigParams params = SmallRig(true);
  const LabRig rig(params);
  const detector::DetectorParams det;
  const LabRenderer renderer(rig, det);
  LabRenderRequest req;
  const double value = 0.5;
  const Image<float> e = renderer.RenderElectrons(Image<float>(1024, 768, static_cast<float>(value)), req);
  const auto& p = params.projector;
  const double transmission = p.black_level + (1 - p.black_level) * std::pow(value, p.gamma);
  const auto& cam = params.sensor.camera;
  const double a = 0.5 * cam.aperture_diameter_m, v = cam.focal_length_m, s_f = rig.focus_distance_m();
  const Eigen::Vector2d c = rig.camera().principal_point_px();
  const Eigen::Vector3d n = rig.screen_normal(), sp = params.sensor.position_m;
  static const double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                               0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
  static const double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                               0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  double worst = 0.0;
  int count = 0;
  ForInteriorPixels(rig, 11, 30.0, [&](int x, int y) {
    const Eigen::Vector2d xi = (Eigen::Vector2d(x + 0.5, y + 0.5) - c) * cam.pitch_m;
    const Eigen::Vector3d focus(xi.x() * s_f / v, xi.y() * s_f / v, s_f);
    double integral = 0.0;  // ∫ L cos⁴θ / v² dA over the disc, polar Gauss–Legendre
    for (int ir = 0; ir < 8; ++ir) {
      const double r = 0.5 * a * (gx[ir] + 1.0);
      for (int ia = 0; ia < 32; ++ia) {
        const double phi = 2.0 * M_PI * (ia + 0.5) / 32;
        const Eigen::Vector3d q(r * std::cos(phi), r * std::sin(phi), 0.0);
        const Eigen::Vector3d d = rig.R_projector_from_sensor() * (focus - q);
        const Eigen::Vector3d o = sp + rig.R_projector_from_sensor() * q;
        const double t = n.dot(Eigen::Vector3d(0, 0, params.screen.distance_m) - o) / n.dot(d);
        const double radiance = transmission * renderer.AnalyticScreenRadiance(o + t * d, n);
        const double dist2 = (xi + q.head<2>()).squaredNorm() + v * v;
        integral += gw[ir] * 0.5 * a * r * (2.0 * M_PI / 32) * radiance * v * v / (dist2 * dist2);
      }
    }
    const int ch = static_cast<int>(detector::ChannelAt(det.bayer, x, y));
    const double expected = cam.optics_transmission * integral * cam.pitch_m * cam.pitch_m * req.exposure_s *
                            renderer.electrons_per_joule()[ch];
    worst = std::max(worst, std::fabs(e.at(x, y) / expected - 1.0));
    ++count;
  });
  std::printf("tilted defocused rig: %d pixels, worst relative error %.3g\n", count, worst);
  ASSERT_GT(count, 500);
  EXPECT_LT(worst, 0.01);
}

TEST(LabRender, ScreenDoorConservesPower) {
  // The fill factor moves light into the open part of each LCD pixel; the
  // frame's total is unchanged. The screen door is resolved (0.4 sensor px
  // per LCD pixel), so each pixel is noisy, but over 3e5 pixels the total's
  // sampling error is ≈ 1e-4.
  LabRigParams params = SmallRig(false);
  const detector::DetectorParams det;
  LabRenderRequest req;
  const Image<float> white(1024, 768, 1.0f);
  double total[2];
  for (int k = 0; k < 2; ++k) {
    params.projector.fill_factor = k == 0 ? 1.0 : 0.6;
    const LabRig rig(params);
    const auto e = LabRenderer(rig, det).RenderElectrons(white, req);
    total[k] = 0.0;
    for (float v : e.data) total[k] += v;
  }
  std::printf("screen door: total %.6g e (fill 1) vs %.6g e (fill 0.6)\n", total[0], total[1]);
  EXPECT_NEAR(total[1] / total[0], 1.0, 1e-3);
}

TEST(LabRender, SameOutputOnAnyThreadCount) {
  const LabRig rig(SmallRig(true));
  const LabRenderer renderer(rig, detector::DetectorParams{});
  LabRenderRequest req;
  req.threads = 1;
  const auto a = renderer.RenderElectrons(Image<float>(1024, 768, 0.7f), req);
  req.threads = 3;
  const auto b = renderer.RenderElectrons(Image<float>(1024, 768, 0.7f), req);
  EXPECT_EQ(a.data, b.data);
}

TEST(LabRender, CullingDarkPixelsChangesNoPixel) {
  // A wide sensor that sees the projected frame and the dark screen around
  // it, tilted and defocused: culled and full renders are bit-identical.
  LabRigParams params = SmallRig(true);
  params.sensor.camera.width_px = 1200;
  params.sensor.camera.height_px = 900;
  const LabRig rig(params);
  const LabRenderer renderer(rig, detector::DetectorParams{});
  LabRenderRequest req;
  req.samples_per_pixel = 4;
  const auto culled = renderer.RenderElectrons(Image<float>(1024, 768, 0.7f), req);
  req.cull_dark_pixels = false;
  const auto full = renderer.RenderElectrons(Image<float>(1024, 768, 0.7f), req);
  EXPECT_EQ(culled.data, full.data);
  int64_t dark = 0;
  for (float v : full.data) dark += v == 0.0f;
  std::printf("culling: %lld of %zu pixels dark\n", static_cast<long long>(dark), full.data.size());
  EXPECT_GT(dark, static_cast<int64_t>(full.data.size() / 10));  // the test exercises culling
}

// scenarios/lab_calibrate.cc renders spot frames as the LCD leak once plus
// the spots alone inside windows: the leak frame + the spots-only frame is
// the full frame (the same samples, so to float rounding), and a windowed
// render equals the full one inside its windows and is 0 outside.
TEST(LabRender, LeakPlusWindowedSpotsIsTheFullFrame) {
  LabRigParams params = SmallRig(true);
  params.projector.black_level = 0.01;
  const LabRig rig(params);
  const LabRenderer renderer(rig, detector::DetectorParams{});
  Image<float> values(1024, 768, 0.0f);
  for (int y = 370; y < 400; ++y) {
    for (int x = 500; x < 530; ++x) values.at(x, y) = 0.8f;
  }
  LabRenderRequest req;
  req.samples_per_pixel = 4;
  const auto full = renderer.RenderElectrons(values, req);
  const auto leak = renderer.RenderElectrons(Image<float>(1024, 768, 0.0f), req);
  LabRenderRequest spots_req = req;
  spots_req.include_black_level = false;
  const auto spots = renderer.RenderElectrons(values, spots_req);
  double worst = 0, peak = 0;
  for (size_t i = 0; i < full.data.size(); ++i) {
    worst = std::max(worst, std::fabs(static_cast<double>(leak.data[i]) + spots.data[i] - full.data[i]));
    peak = std::max(peak, static_cast<double>(full.data[i]));
  }
  EXPECT_LT(worst, 1e-5 * peak);
  spots_req.windows = {{300, 200, 340, 260}};
  const auto windowed = renderer.RenderElectrons(values, spots_req);
  for (int y = 0; y < windowed.height; ++y) {
    for (int x = 0; x < windowed.width; ++x) {
      const bool inside = x >= 300 && x < 340 && y >= 200 && y < 260;
      ASSERT_EQ(windowed.at(x, y), inside ? spots.at(x, y) : 0.0f) << x << ", " << y;
    }
  }
}

TEST(LabRender, RejectsBadRequests) {
  const LabRig rig(SmallRig(false));
  const LabRenderer renderer(rig, detector::DetectorParams{});
  LabRenderRequest req;
  EXPECT_THROW(renderer.RenderElectrons(Image<float>(100, 100, 0.5f), req), InputError);
  EXPECT_THROW(renderer.RenderElectrons(Image<float>(1024, 768, 1.5f), req), InputError);
  req.samples_per_pixel = 10;
  EXPECT_THROW(renderer.RenderElectrons(Image<float>(1024, 768, 0.5f), req), InputError);
}

}  // namespace
}  // namespace starsim::sim
