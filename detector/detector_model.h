// The Bayer CMOS detector: the noise chain of Dzamba (2009) eq. 3.1 in
// EMVA 1288 terms (detector/detector_model.h).
//
// Eq. 3.1 writes the digitised signal of pixel (a, b) as
//     D = (K(a,b) I + N_DC + N_S + N_R) A + N_Q.
// This model computes, per pixel and frame (units in the names):
//   μ_e   = K(a,b) · light_e + d(a,b) · t · 2^((T − T_ref)/T_double)
//             K: PRNU gain map, mean 1 (eq. 3.1's K, "FPN" in the thesis)
//             d: dark-current map at T_ref — DSNU and hot pixels (N_DC)
//   n_e   ~ Poisson(μ_e)             shot noise of signal and dark current (N_S)
//   n_e   ← min(n_e, full well), then the optional nonlinearity n(1 − β n/FW)
//   s_e   = n_e + σ_pre · z + c_b + r_a(t) + c_b(t)
//             σ_pre² = σ_read² + σ_kTC² (σ_kTC = √(k T C)/q, 0 with CDS) (N_R)
//             c_b: column offset FPN (fixed), r_a(t), c_b(t): 1/f row and
//             column noise (temporal, correlated along the readout)
//   D     = clamp(round(black(T) + K_sys · A · s_e + σ_adc · z'), 0, 2^bits − 1)   (N_Q)
// with K_sys the conversion gain (DN/e⁻ at A = 1; EMVA 1288's K = K_sys·A).
// Pixels of the optical-black border (section 3.2.2) see no light but keep
// their dark current, bias and noise.
//
// Fixed versus temporal. The maps K, d and c are a pure function of
// `sensor_serial` (Stream::kSensorFixedPattern): the same camera in every
// run, seed, shard, thread count and window. Every temporal draw is keyed by
// (frame seed, trial, frame, sensor pixel index), so a window renders the
// same pixels as the whole frame.
//
// Defaults: the thesis prototype (section 1.2: 5 MP 2592×1944 GRBG CMOS,
// 12-bit), an MT9P031-class sensor. docs/detector.md gives each default's
// source.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "detector/bayer.h"
#include "detector/frame.h"
#include "core/spectrum.h"

namespace starsim::detector {

struct DetectorParams {
  BayerPattern bayer = BayerPattern::kGRBG;
  int adc_bits = 12;
  // Gain and range.
  double gain_dn_per_e = 0.618;        // conversion gain at A = 1: (4095 − black) DN / full well
  double analog_gain = 1.0;            // A of eq. 3.1
  double full_well_e = 6457.0;         // MT9P031 SNR_max 38.1 dB → 10^(38.1/10) e⁻
  double nonlinearity = 0.0;           // fractional signal deficit at full well, [0, 0.5)
  double black_level_dn = 100.0;
  double black_level_drift_dn_per_c = 0.0;  // bias change with temperature from temperature_c
  // Temporal noise.
  double read_noise_e = 2.0;           // white, input referred: 6457 e⁻ / 10^(70.1/20)
  double adc_noise_dn = 0.0;           // after the amplifier
  bool correlated_double_sampling = true;   // removes the reset (kTC) noise
  double sense_node_capacitance_f = 1.0e-15;  // C of the kTC noise √(kTC)/q
  double row_noise_e = 0.0;            // rms of the 1/f row offsets
  double column_noise_e = 0.0;         // rms of the 1/f column offsets (temporal)
  double flicker_exponent = 1.0;       // PSD ∝ 1/f^α along rows and columns
  // Dark current.
  double dark_current_e_per_s = 10.8;  // mean at dark_reference_c: thesis 3.3, 6 DN over 0.1–1 s
  double dark_reference_c = 20.0;
  double dark_doubling_c = 8.0;        // dark current doubles every 8 °C
  double temperature_c = 20.0;         // sensor temperature (per exposure override)
  double temperature_min_c = -30.0;    // validity of the model (MT9P031 operating range)
  double temperature_max_c = 70.0;
  // Fixed pattern, from sensor_serial.
  uint64_t sensor_serial = 1;
  double dsnu_e_per_s = 3.0;           // rms of the dark-current map (log-normal), hot pixels aside
  double hot_pixel_fraction = 1e-4;
  double hot_pixel_min_e_per_s = 100.0;   // hot-pixel dark currents are log-uniform in [min, max]
  double hot_pixel_max_e_per_s = 10000.0;
  double prnu_fraction = 0.0067;       // rms of K(a,b) − 1
  double column_fpn_e = 0.0;           // rms of the fixed column offsets
  OpticalBlackBorder optical_black;
  QuantumEfficiency qe = QuantumEfficiency::Default();

  // The same sensor with no fixed pattern (PRNU, DSNU, hot pixels, column
  // FPN): an ideal reference for tests of the temporal noise.
  DetectorParams WithoutFixedPattern() const {
    DetectorParams p = *this;
    p.prnu_fraction = p.dsnu_e_per_s = p.hot_pixel_fraction = p.column_fpn_e = 0.0;
    return p;
  }
  double SystemGainDnPerE() const { return gain_dn_per_e * analog_gain; }
  double MaxDn() const;
  // σ of the reset noise in e⁻: √(k T C)/q, or 0 with correlated double sampling.
  double ResetNoiseE(double temperature_c) const;
};

// Throws InputError(source, "detector.<key>", ...) for a parameter outside
// its accepted range (negative noise, gain or full well <= 0, ADC bits
// outside 1–16, temperature outside the model's validity, ...).
void ValidateDetectorParams(const DetectorParams& params, const std::string& source);

// Where on the sensor a frame lies, and which realisation it is.
struct ExposureRequest {
  double exposure_s = 0.1;
  uint64_t seed = 0;
  uint64_t trial = 0;
  uint64_t frame = 0;
  int sensor_width_px = 0;   // full sensor, for the RNG pixel index and the fixed maps
  int sensor_height_px = 0;
  int origin_x_px = 0;       // window origin on the sensor
  int origin_y_px = 0;
  int threads = 0;           // 0 = all cores
  std::optional<double> temperature_c;  // default: DetectorParams::temperature_c
};

// The fixed-pattern truth of one sensor, on the full grid.
struct FixedPattern {
  int width = 0, height = 0;
  Image<float> prnu_gain;         // K(a, b), mean 1
  Image<float> dark_e_per_s;      // dark current at dark_reference_c, incl. hot pixels
  std::vector<float> column_offset_e;
  std::vector<uint8_t> hot;       // 1 where a hot pixel was placed
};

class DetectorModel {
 public:
  explicit DetectorModel(const DetectorParams& params);

  // Digitises the expected electrons from light per pixel of a window
  // (noiseless, before dark current) into a frame with its metadata.
  Frame Expose(const Image<float>& light_e, const ExposureRequest& request) const;
  // The same into a caller's frame, reusing its pixel buffer when the size
  // matches (for loops over many frames).
  void ExposeInto(const Image<float>& light_e, const ExposureRequest& request, Frame* frame) const;
  // A dark frame (shutter closed) of the window request describes.
  Frame ExposeDark(int width_px, int height_px, const ExposureRequest& request) const;

  // The noiseless mean electrons of each pixel of a window before the full
  // well: K(a,b) · light + d(a,b) · t · 2^((T − T_ref)/T_double), with the
  // optical-black border dark — the truth behind a frame.
  Image<float> ExpectedElectrons(const Image<float>& light_e, const ExposureRequest& request) const;

  // Mean dark electrons per pixel (the map's mean, hot pixels included).
  double DarkElectrons(double exposure_s) const;
  double DarkElectrons(double exposure_s, double temperature_c) const;
  // 2^((T − T_ref)/T_double).
  double DarkScale(double temperature_c) const;

  // The fixed maps of this sensor at the given size (built once, shared).
  const FixedPattern& Pattern(int sensor_width_px, int sensor_height_px) const;

  const DetectorParams& params() const { return params_; }

 private:
  struct Cache;
  void ExposeInto(int width_px, int height_px, const ExposureRequest& request, const Image<float>* light_e,
                  Frame* frame) const;
  DetectorParams params_;
  std::shared_ptr<Cache> cache_;
};

}  // namespace starsim::detector
