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
//
// Illumination check (section 3.4.1, Fig. 3.3): per pixel, e_i against ẽ_i
// over the n₁ positions should lie on a line of slope K̂. σ_m (eq. 3.11) is
// the scatter about it; the pixels of least and most scatter are the
// figure's "strongest" and "weakest". A card that did not move between
// positions (illumination changing by less than min_illumination_change)
// leaves fixed illumination structure inseparable from the gain: rejected.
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
  detector::FrameMetadata geometry;  // of the first dark (size, window origin, Bayer phase, ADC)
  double ob_mean_dn = 0;       // border mean of the stack (NaN without a border)
  double exposure_s = 0, temperature_c = 0;
  int frames = 0;
  // The dark to subtract from a frame whose border mean is frame_ob_mean_dn
  // (NaN: no tracking) at pixel (x, y).
  double DarkAt(int x, int y, double frame_ob_mean_dn) const;
  double ShiftFor(double frame_ob_mean_dn) const;  // the bias change since the reference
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
  detector::FrameMetadata geometry_;
  std::vector<double> sum_, sum2_;
  std::vector<detector::Frame> kept_;
};

struct FpnOptions {
  int window_px = 19;     // W of eq. 3.8 (odd); the thesis used 19
  double outlier_p = 3.0; // p of eq. 3.12
  // Median over pixels of the relative SD of ẽ_i across positions below
  // which the card is taken not to have moved (section 3.4.1 check).
  double min_illumination_change = 0.01;
  int threads = 0;        // 0 = all cores; never changes the result
};

// Section 3.4.1 / Fig. 3.3: how well each pixel follows e_i = K̂ ẽ_i.
struct IlluminationCheck {
  double median_illumination_change = 0;  // median over pixels of SD_i(ẽ_i) / mean_i(ẽ_i)
  double sigma_bar = 0;                   // σ̄: image mean of σ_m (eq. 3.11)
  struct Pixel {
    int x = 0, y = 0;
    double sigma_m = 0, k_hat = 0;
    std::vector<double> e_dn, e_tilde_dn;  // per position (Fig. 3.3's points)
  };
  Pixel strongest, weakest;               // least and most scatter, away from the edges
};

// Streams card positions; keeps m_i and ẽ_i of every position as 16-bit
// fixed point (4 bytes per pixel per position: 1.1 GB for 56 positions of
// 5 MP) for the outlier pass and the illumination check. The m_i step is
// 2⁻¹⁵ (adds 9e-6 rms to K̂), ẽ_i's is 1/16 DN for a 12-bit ADC.
class FpnEstimator {
 public:
  FpnEstimator(const DarkReference& dark, FpnOptions options = {});
  // The n₂ frames of one card position (one configuration). Frames must
  // match the dark reference in size, window origin, Bayer phase and exposure.
  void AddConfiguration(const std::vector<detector::Frame>& frames);
  // K̂ (eq. 3.13) and, per pixel, how many positions survived eq. 3.12.
  // Throws InputError when the illumination did not change between positions.
  Image<float> Finish(std::vector<uint16_t>* kept_per_pixel = nullptr) const;
  IlluminationCheck CheckIllumination(const Image<float>& k_hat) const;

  int configurations() const { return static_cast<int>(slopes_.size()); }
  int64_t clipped_slopes() const { return clipped_; }
  // Pixels that reached the full well in a flat (hot pixels, mostly): no
  // gain is measurable there, so K̂ = 1 and they belong in a defect list.
  bool IsDefect(size_t pixel) const { return !defect_.empty() && defect_[pixel]; }
  int64_t DefectCount() const;

 private:
  double MedianIlluminationChange() const;
  IlluminationCheck::Pixel PixelPoints(int x, int y, double sigma_m, double k_hat) const;

  const DarkReference& dark_;
  FpnOptions options_;
  double e_tilde_scale_ = 16;                  // codes per DN
  std::vector<std::vector<uint16_t>> slopes_;   // m_i · 2¹⁵ per configuration
  std::vector<std::vector<uint16_t>> e_tilde_;  // ẽ_i · e_tilde_scale_
  int64_t clipped_ = 0;                         // m_i outside [0, 2)
  std::vector<uint8_t> defect_;                 // per pixel: saturated in some flat
  Image<double> e_scratch_;                     // eq. 3.5's mean, reused between positions
};

// The statistical floor of K̂ at one pixel (docs/detector.md derives it).
// Each position's slope m_i = e_i / ẽ_i carries the temporal noise of the
// n₂-frame mean, σ²_i = [g²(K I_i + d + σ_r²) + 1/12] / n₂ in DN², and the
// dark reference's error, σ²_D = [g²(d + σ_r²) + 1/12] / n_dark, which is
// the same at every position. So
//   var(K̂) = (1 − 1/N_W) [Σ_i σ²_i / (g K I_i)² + σ²_D (Σ_i 1 / (g K I_i))²] / n₁² + σ_K² / N_W,
// where (1 − 1/N_W) is the share of the pixel's own noise that ẽ_i does not
// cancel and σ_K² / N_W the PRNU mean of its window, which K̂ is relative to
// (N_W same-colour pixels). I_i: expected photo-electrons before PRNU at
// position i; d: dark electrons.
struct GainFloorNoise {
  double gain_dn_per_e = 1, read_noise_e = 0, prnu_fraction = 0;
  int frames_per_position = 1, dark_frames = 1;
};
// The per-pixel sums over positions, built one position at a time.
struct GainFloorSums {
  double flat_var = 0;    // Σ_i σ²_i / (g K I_i)²
  double inv_signal = 0;  // Σ_i 1 / (g K I_i)
  int positions = 0;
  void Add(double k, double light_e, double dark_e, const GainFloorNoise& noise);
};
double GainFloorVariance(const GainFloorSums& sums, double dark_e, int window_pixels, const GainFloorNoise& noise);

// Same-colour pixels inside the W × W window around (x, y), edges truncated.
int SameColourWindowCount(const detector::FrameMetadata& geometry, int width, int height, int x, int y, int window_px);

// The W × W mean over same-colour pixels of every pixel (eq. 3.8 per
// colour), leaving out pixels whose `exclude` byte is set (0 where all are).
Image<double> SameColourBoxMean(const Image<double>& values, const detector::FrameMetadata& geometry, int window_px,
                                int threads = 0, const std::vector<uint8_t>* exclude = nullptr);

// D_c of eq. 3.2 for a whole frame, in DN above the dark (negative values
// pinned to zero when pin_negative).
Image<float> CorrectFrame(const detector::Frame& frame, const DarkReference& dark, const Image<float>& k_hat,
                          bool pin_negative = false);

// The corrected frame as a frame again, for tools that take raw DN (star
// detection): D_c plus the frame's black level, rounded and clipped to the
// ADC range. The rounding adds 1/12 DN² of variance.
detector::Frame CorrectedFrame(const detector::Frame& frame, const DarkReference& dark, const Image<float>& k_hat);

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
