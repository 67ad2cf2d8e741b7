// The lens-survey rig of Dzamba (2009) section 4.2 (sim/lens_rig.h).
//
// A pinhole lit by a lamp sits at the focus of a collimator (or at a finite
// distance); the sensor rides a 3-axis motion platform whose joints carry
// 0.002° (1σ) of noise. Each survey image is one spot: the platform's
// commanded joint angles (what the angle record says) plus noise (the truth)
// turn the beam into the sensor frame; the Seidel lens maps it to the ideal
// image point, W311 displaces it (Δr = 2 F# W311 H³), the tilted and offset
// detector intercepts the chief ray, and the local defocus from the
// detector's tilt and I_z plus the lens' W220 H² shapes the PSF, which is
// rendered per image with optics::MonochromaticPsf at the lamp's
// equal-electron wavelength nodes per Bayer channel, binned into pixels by
// area, and exposed through detector::DetectorModel (eq. 3.1) into a window
// frame around the spot.
//
// Geometry and sign conventions are those of calib/lens_calibration.h (this
// file implements them independently, as the truth). The scan (section 4.4):
// `rings` off-axis angles from `off_axis_min_deg` to `off_axis_max_deg` ×
// `rolls` rotations about the boresight, 21 × 36 = 756 by default.
// The lamp is a 6000 K blackbody (the xenon arc's visible continuum is close
// to one; its near-IR lines are ignored).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "detector/detector_model.h"
#include "detector/frame.h"
#include "optics/seidel.h"
#include "core/spectrum.h"

namespace starsim::sim {

struct LensRigJoints {
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
};

// The rig's unknowns: what the calibration must recover.
struct LensRigTruth {
  double lx_m = 1.0e-3, ly_m = -0.6e-3;       // pinhole offset in the collimator focal plane
  double phi_rad = 0.05 * M_PI / 180;         // detector tilt about x
  double theta_rad = -0.03 * M_PI / 180;      // about y
  double psi_rad = 0.2 * M_PI / 180;          // rotation about the boresight
  double ix_m = 15e-6, iy_m = -10e-6;         // detector offsets in its plane
  double iz_m = -13.6e-6;                     // focus: design −14.4 µm (W020 = 0.45 µm) + 0.8 µm error
};

struct LensRigConfig {
  int width_px = 2592, height_px = 1944;
  double pitch_m = 2.2e-6;
  double focal_length_m = 12e-3;
  double f_number = 2.0;
  // The thesis prototype's Seidel terms except W020, which is the focus I_z here.
  optics::SeidelLens lens = [] {
    optics::SeidelLens l = optics::SeidelLens::ThesisPrototype();
    l.w.w020_m = 0.0;
    return l;
  }();
  LensRigTruth truth;
  double source_distance_m = std::numeric_limits<double>::infinity();  // ∞ = collimated
  double collimator_focal_length_m = 0.5;
  double lamp_temperature_k = 6000.0;
  int wavelengths_per_channel = 3;
  double source_green_e = 30000.0;             // electrons the green channel would collect from the spot
  double exposure_s = 0.05;
  double platform_noise_rad = 0.002 * M_PI / 180;
  int rings = 21, rolls = 36;
  double off_axis_min_deg = 0.5, off_axis_max_deg = 15.0;
  int window_px = 32;                          // frame window around the spot
  int samples_per_pixel = 6, grid_n = 120;     // Fourier sampling (calib/lens_calibration.h)
  detector::DetectorParams detector = detector::DetectorParams{}.WithoutFixedPattern();
  uint64_t seed = 1;
  int threads = 0;
};

// Throws InputError (naming `source` and the YAML key) for invalid values.
void ValidateLensRigConfig(const LensRigConfig& config, const std::string& source);

struct LensRigImage {
  std::string name;                 // "lens_0000"
  detector::Frame frame;            // window on the full sensor
  LensRigJoints commanded, actual;  // the angle record; the truth
  bool on_sensor = false;           // the chief ray lands on the sensor
  double chief_x_px = 0, chief_y_px = 0;        // true chief ray
  double centroid_x_px = 0, centroid_y_px = 0;  // true energy centroid (green)
  double h = 0, azimuth_rad = 0, w020_m = 0;    // true field height, radial direction, local defocus
};

class LensRig {
 public:
  explicit LensRig(const LensRigConfig& config);
  int ImageCount() const { return config_.rings * config_.rolls; }
  LensRigJoints Commanded(int index) const;
  LensRigImage Render(int index) const;   // thread safe
  std::vector<LensRigImage> RenderAll(const std::function<void(int, int)>& progress = {}) const;
  const LensRigConfig& config() const { return config_; }
  // The lamp's equal-electron nodes per channel (wavelength m, weight per green electron).
  const std::array<std::vector<double>, 3>& node_wavelength_m() const { return wavelength_m_; }
  const std::array<std::vector<double>, 3>& node_weight() const { return weight_; }
  const Spectrum& lamp() const { return lamp_; }

 private:
  LensRigConfig config_;
  detector::DetectorModel detector_;
  Spectrum lamp_;
  std::array<std::vector<double>, 3> wavelength_m_, weight_;
};

}  // namespace starsim::sim
