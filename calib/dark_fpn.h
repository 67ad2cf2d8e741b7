// Dark reference and fixed-pattern (gain) calibration after Healey &
// Kondepudy (1994), as Dzamba (2009) chapter 3 adapts it to a GRBG detector
// (calib/dark_fpn.h).
//
// Dark reference (eq. 3.3–3.4): the mean of n_dark dark frames,
//     D̂_DC(a, b) = Σ_i D_dark,i(a, b) / n_dark,
// optionally a sigma-clipped mean. When the frames have an optical-black
// border (section 3.2.2), its mean is recorded, and a later frame's border
// mean shifts the reference by the bulk bias change (temperature, exposure).
//
// Gain map K̂ (eq. 3.5–3.13): for each of n₁ card positions, the dark-
// corrected temporal mean of its n₂ frames e_i (eq. 3.5), its W × W spatial
// mean over pixels of the same colour ẽ_i (eq. 3.8 per Bayer colour, as the
// thesis requires for a colour detector), the slope m_i = e_i / ẽ_i
// (eq. 3.10), m̄ its mean over positions (eq. 3.9), σ_m its per-pixel SD
// (eq. 3.11) and σ̄ the image mean of σ_m; values with |m_i − m̄| > p σ̄ are
// dropped (eq. 3.12) and K̂ is the mean of the rest (eq. 3.13).
//
// Correction (eq. 3.2): D_c = (D − D̂_DC) / K̂.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"
#include "detector/frame.h"

namespace starsim::calib {

// Mean DN of a frame's optical-black border (metadata optical_black_px);
// NaN when the frame has none.
double OpticalBlackMeanDn(const detector::Frame& frame);

struct DarkReference {
  Image<float> dark_dn;        // D̂_DC, bias included
  double ob_mean_dn = 0;       // border mean of the stack (NaN without a border)
  double exposure_s = 0, temperature_c = 0;
  int frames = 0;
  // The dark to subtract from a frame whose border mean is frame_ob_mean_dn
  // (NaN: no tracking) at pixel (x, y).
  double DarkAt(int x, int y, double frame_ob_mean_dn) const;
};

struct DarkReferenceOptions {
  bool sigma_clip = false;  // reject values beyond clip_sigma of each pixel's mean (two passes)
  double clip_sigma = 3.0;
};

// Streams dark frames (constant memory without clipping; with clipping the
// frames are kept for the second pass).
class DarkReferenceBuilder {
 public:
  explicit DarkReferenceBuilder(DarkReferenceOptions options = {});
  void Add(const detector::Frame& dark);
  DarkReference Finish() const;

 private:
  DarkReferenceOptions options_;
  int width_ = 0, height_ = 0, frames_ = 0;
  double exposure_s_ = 0, temperature_c_ = 0, ob_sum_ = 0;
  std::vector<double> sum_, sum2_;
  std::vector<detector::Frame> kept_;
};

struct FpnOptions {
  int window_px = 19;     // W of eq. 3.8 (odd); the thesis used 19
  double outlier_p = 3.0; // p of eq. 3.12
};

// Streams card positions; keeps the n₁ slope images m_i (4 bytes per pixel
// per position) for the outlier pass.
class FpnEstimator {
 public:
  FpnEstimator(const DarkReference& dark, FpnOptions options = {});
  // The n₂ frames of one card position (one configuration).
  void AddConfiguration(const std::vector<detector::Frame>& frames);
  // K̂ (eq. 3.13) and, per pixel, how many positions survived eq. 3.12.
  Image<float> Finish(std::vector<uint16_t>* kept_per_pixel = nullptr) const;

  int configurations() const { return static_cast<int>(slopes_.size()); }

 private:
  const DarkReference& dark_;
  FpnOptions options_;
  detector::FrameMetadata geometry_;
  std::vector<std::vector<float>> slopes_;  // m_i per configuration
};

// The W × W mean over same-colour pixels of every pixel (eq. 3.8 per colour).
Image<double> SameColourBoxMean(const Image<double>& values, const detector::FrameMetadata& geometry, int window_px);

// D_c of eq. 3.2 for a whole frame, in DN above the dark (negative values
// pinned to zero when pin_negative).
Image<float> CorrectFrame(const detector::Frame& frame, const DarkReference& dark, const Image<float>& k_hat,
                          bool pin_negative = false);

// Windowed smoothness of eq. 3.14 per colour: σ_δ(a, b) = the RMS deviation
// of the same-colour pixels of the W × W window around (a, b) from their
// mean; summarised per colour as its mean and SD over the image (the two
// columns of Table 3.1). Pixels within W/2 of the edge are left out.
struct WindowVariation {
  std::string channel;
  double mean = 0, sd = 0;  // of σ_δ, in the image's units (DN)
};
std::vector<WindowVariation> WindowedVariation(const Image<double>& image, const detector::FrameMetadata& geometry,
                                               int window_px);

// The calibration in a compact fixed-point form (section 3.5.1): the dark
// reference as one byte per pixel above a base, in steps of dark_step_dn,
// and K̂ as one or two bytes per pixel around 1.
struct CompactCalibration {
  int width = 0, height = 0;
  double dark_base_dn = 0, dark_step_dn = 0.5;
  std::vector<uint8_t> dark;       // D̂_DC = base + step · code; 255: in the exception list (hot pixels)
  std::vector<std::pair<uint32_t, float>> dark_exceptions;  // (pixel, D̂_DC), sorted by pixel
  int gain_bytes = 1;              // 1: K̂ = 1 + (code − 128)/1024 (±12.5%); 2: 1 + (code − 32768)/2^18 (±12.5%)
  std::vector<uint16_t> gain;
  int64_t gain_clipped = 0;
  double BytesPerPixel() const {
    return 1.0 + gain_bytes + 8.0 * static_cast<double>(dark_exceptions.size()) / static_cast<double>(dark.size());
  }
  double Dark(size_t i) const;
  double Gain(size_t i) const;
};

CompactCalibration Compact(const DarkReference& dark, const Image<float>& k_hat, double dark_step_dn, int gain_bytes);

}  // namespace starsim::calib
