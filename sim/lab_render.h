// Radiometric rendering of the lab rig (sim/lab_render.h): what the sensor
// collects of a projector image, in expected electrons per pixel.
//
// For each sensor pixel, n = k² stratified samples pair a point p on the
// pixel (a k × k grid) with a point q on the lens aperture (a k × k grid
// mapped to the disc, Shirley–Chiu concentric map), each point jittered
// inside its stratum. The sets are drawn once per frame from (seed, frame,
// set) by a counter-based hash and each pixel takes the set a hash of its
// index picks, so a frame is bit-identical on any thread count. The thin lens (principal distance v =
// the camera focal length, focused at distance s_f) sends the ray from q
// towards the point of the focus plane conjugate to p; the 16 rays of a
// pixel go to Embree as one rtcIntersect16 packet.
//
// Radiometry (docs/lab.md), SI:
//   projector pixel power     P = P_white / (W H) · T(value) · cos^m α / fill
//                             (only inside the pixel's open square; T =
//                             black + (1 − black) value^γ)
//   radiant intensity         I = P f_P² / (a_P cos³ α)  (pixel solid angle
//                             a_P cos³ α / f_P², a_P = pitch², times the
//                             projector distortion's area ratio)
//   screen irradiance         E = I cos β / R²  = P f_P² |n·X| / (a_P X_z³)
//   screen radiance           L = ρ E / π  (Lambertian)
//   sensor irradiance         E_s(p) = τ ∫_aperture L cos⁴θ / v² dA
//                             (radiance is conserved through the lens;
//                             cos θ = v / |p − q| in image space)
//   electrons                 e = t_exp a_S |J_dist| E_s · e_per_J(channel)
// The aperture integral is estimated as W(h) Σ L_i w_i / Σ w_i with w =
// cos⁴θ / v² and W(h) = ∫ w dA in closed form (the disc's irradiance per unit
// radiance at image height h): exact for a uniform screen, and far less
// noisy than the plain mean when L varies slowly across the aperture.
// with e_per_J = ∫ n(λ) QE_c(λ) dλ / ∫ n(λ) hc/λ dλ for the lamp's photon
// spectrum n(λ) (a blackbody of the projector's colour temperature in a
// 400–700 nm band) and the pixel's Bayer channel.
//
// The Seidel PSF of optics/ is not applied (only the thin-lens defocus);
// see docs/lab.md.
#pragma once

#include <cstddef>  // core/image.h uses size_t without including it
#include <array>
#include <cstdint>
#include <vector>

#include "core/image.h"
#include "detector/detector_model.h"
#include "sim/lab_rig.h"

namespace starsim::sim {

struct LabRenderRequest {
  double exposure_s = 1e-3;
  int samples_per_pixel = 16;  // a perfect square, 1..1024
  // Skip pixels whose chief ray lands well outside the projected image
  // (their light is exactly 0; the margin covers defocus and the pixel's
  // footprint). Off renders every pixel — the test that culling is exact.
  bool cull_dark_pixels = true;
  // Render only the pixels inside these windows (x0, y0, x1, y1: columns
  // [x0, x1) × rows [y0, y1)), all others 0: for frames of a few spots whose
  // light the caller knows stays inside (scenarios/lab_calibrate.cc). Empty =
  // every pixel.
  std::vector<std::array<int, 4>> windows;
  // Off: the LCD leak (ProjectorParams::black_level) is left out, so the
  // frame is the spots alone; a frame is linear in the pixel powers, so a
  // frame of value-0 pixels (the leak alone) plus this one is the full frame.
  bool include_black_level = true;
  uint64_t seed = 1;
  uint64_t frame = 0;          // part of the sampling key
  int threads = 0;             // 0 = all cores; never changes the output
};

class LabRenderer {
 public:
  LabRenderer(const LabRig& rig, const detector::DetectorParams& detector);

  // Expected light electrons per sensor pixel (before dark current and
  // noise; give it to DetectorModel::Expose) for a projector image of
  // values in [0, 1] (rig projector size). Throws InputError for a wrong
  // image size, values outside [0, 1] or a bad sample count.
  Image<float> RenderElectrons(const Image<float>& projector_values, const LabRenderRequest& request) const;

  // Electrons per joule of lamp light for each channel (R, G, B).
  const std::array<double, 3>& electrons_per_joule() const { return e_per_j_; }
  // Radiance of the screen (W m⁻² sr⁻¹) at a point on it lit through LCD
  // position lcd_px with value 1, no screen door (for analytic checks).
  double AnalyticScreenRadiance(const Eigen::Vector3d& screen_point_m, const Eigen::Vector3d& normal) const;

 private:
  const LabRig& rig_;
  detector::DetectorParams detector_;
  std::array<double, 3> e_per_j_{};
};

}  // namespace starsim::sim
