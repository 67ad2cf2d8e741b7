// The Bayer CMOS detector, first version (detector/detector_model.h).
//
// Dzamba (2009) eq. 3.1 writes the digitised signal as
//     D = (K I + N_DC + N_S + N_R) A + N_Q.
// This version models, per pixel:
//     n_e   ~ Poisson(μ_light + μ_dark),  μ_dark = dark current × exposure
//             (shot noise of signal and dark current together: a sum of
//             independent Poisson variables is Poisson, eq. 3.1's N_S, N_DC)
//     n_e   ← min(n_e, full well)
//     DN    = clamp(round(black level + g (n_e + N(0, σ_read²))), 0, 2^bits − 1)
// with g the system gain in DN per electron (EMVA 1288's K). PRNU, DSNU, hot
// pixels, reset and 1/f noise and the optical-black border are the detector
// issue's; they slot in behind Expose().
//
// Randomness: shot noise comes from Stream::kShotNoise and read noise from
// Stream::kReadNoise, each keyed by (trial, frame, pixel) with the pixel's
// index on the FULL sensor grid, so a window renders the same pixels as the
// whole frame, on any number of threads.
//
// Defaults are the thesis prototype class (5 MP GRBG, 12-bit); the numbers
// below are assumptions in the range of MT9P031-class datasheets, not
// measurements of the thesis camera, and are listed in docs/detector.md.
#pragma once

#include <cstdint>
#include <string>

#include "core/image.h"
#include "detector/bayer.h"
#include "detector/frame.h"
#include "optics/spectrum.h"

namespace starsim::detector {

struct DetectorParams {
  BayerPattern bayer = BayerPattern::kGRBG;
  int adc_bits = 12;
  double gain_dn_per_e = 0.5;          // 4095 DN ≈ 8190 e⁻
  double full_well_e = 8000.0;
  double black_level_dn = 100.0;
  double read_noise_e = 5.0;           // rms, white
  double dark_current_e_per_s = 12.0;  // at temperature_c
  double temperature_c = 20.0;
  optics::QuantumEfficiency qe = optics::QuantumEfficiency::Default();
};

// Where on the sensor a frame lies, and which realisation it is.
struct ExposureRequest {
  double exposure_s = 0.1;
  uint64_t seed = 0;
  uint64_t trial = 0;
  uint64_t frame = 0;
  int sensor_width_px = 0;   // full sensor, for the RNG pixel index
  int sensor_height_px = 0;
  int origin_x_px = 0;       // window origin on the sensor
  int origin_y_px = 0;
  int threads = 0;           // 0 = all cores
};

class DetectorModel {
 public:
  explicit DetectorModel(const DetectorParams& params) : params_(params) {}

  // Digitises the expected electrons from light per pixel of a window
  // (noiseless, before dark current) into a frame with its metadata.
  Frame Expose(const Image<float>& light_e, const ExposureRequest& request) const;

  // Mean electrons of dark current per pixel for an exposure.
  double DarkElectrons(double exposure_s) const { return params_.dark_current_e_per_s * exposure_s; }

  const DetectorParams& params() const { return params_; }

 private:
  DetectorParams params_;
};

}  // namespace starsim::detector
