// Star centroids from a frame window (calib/centroid.h).
//
// A star is cut out of the raw frame as a Stamp: its pixels in electrons,
// (DN − black level) / gain, each with the local background and the read
// variance, grouped by how the Bayer mosaic is handled (BayerMode):
//   kPerChannel  every pixel, one flux per colour channel ("gain
//                normalisation": the centroiders rescale each channel by its
//                own flux, the fits carry one amplitude per channel) — default;
//   kGreenOnly   the green pixels only (half the pixels, one flux);
//   kBin2x2      2×2 super-pixels on the full-sensor grid (colour-neutral,
//                one flux, a quarter of the samples, 4× the read variance).
//
// Estimators (docs/centroiding.md):
//   kThesisMoment  first moment of the raw window, eqs. 2.33–2.35 (no
//                  background subtraction; calib/detection.h runs the full
//                  thesis pipeline);
//   kCog           background-subtracted windowed centre of gravity;
//   kIwcog         iteratively weighted CoG (Gaussian weight of the PSF width
//                  at the current estimate, iterated to a fixed point);
//   kGaussLsq      least-squares fit of a pixel-integrated Gaussian (erf
//                  differences), unweighted as eq. 4.7;
//   kGaussMl       Poisson maximum likelihood of the same model, read noise
//                  as the shifted-Poisson d + σ_r² ~ Poisson(μ + σ_r²).
// The two fits are solved by a built-in Levenberg–Marquardt on the analytic
// gradient and Gauss–Newton / Fisher matrix of the separable model (the ML
// cost is half the Poisson deviance, the negative log-likelihood + const);
// FitSolver::kCeres solves the same problem with Ceres on the signed
// deviance residuals, as a reference.
//
// Coordinates: continuous image coordinates on the full sensor grid, the
// centre of pixel (i, j) at (i + 0.5, j + 0.5) (docs/conventions.md).
#pragma once

#include <algorithm>

#include <array>
#include <limits>
#include <string>
#include <string_view>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "detector/frame.h"

namespace starsim::calib {

enum class BayerMode { kPerChannel, kGreenOnly, kBin2x2 };
inline constexpr std::array<BayerMode, 3> kBayerModes = {BayerMode::kPerChannel, BayerMode::kGreenOnly, BayerMode::kBin2x2};
std::string_view BayerModeName(BayerMode mode);               // "per-channel", "green", "bin2x2"
std::optional<BayerMode> ParseBayerMode(std::string_view name);
std::vector<std::string> BayerModeNames();                    // in the order of kBayerModes

enum class CentroidMethod { kThesisMoment, kCog, kIwcog, kGaussLsq, kGaussMl };
// Every method, in the order of names, CSV columns and plots.
inline constexpr std::array<CentroidMethod, 5> kCentroidMethods = {
    CentroidMethod::kThesisMoment, CentroidMethod::kCog, CentroidMethod::kIwcog, CentroidMethod::kGaussLsq,
    CentroidMethod::kGaussMl};
std::string_view CentroidMethodName(CentroidMethod method);  // "thesis", "cog", "iwcog", "lsq", "ml"
std::optional<CentroidMethod> ParseCentroidMethod(std::string_view name);
std::vector<std::string> CentroidMethodNames();              // in the order of kCentroidMethods
std::string CentroidMethodList();                            // "thesis, cog, iwcog, lsq, ml"

// What the centroider must be told about the camera that a frame does not carry.
struct NoiseModel {
  double read_noise_e = 5.0;  // rms; the default camera (scenarios/default_sky.yaml)
  double extra_var_e2 = 0.0;  // more white variance per pixel, e.g. an uncalibrated DSNU² t²
};

struct StampPixel {
  int x0 = 0, y0 = 0;        // top-left corner on the full sensor grid (window-local + origin)
  int size = 1;              // 1, or 2 for a binned super-pixel
  int group = 0;             // flux group: the Bayer channel in kPerChannel, else 0
  double signal_e = 0;       // measured electrons, background included
  double background_e = 0;   // local background estimate, electrons
  double read_var_e2 = 0;    // read + quantisation variance, e⁻²
  bool saturated = false;
  double cx() const { return x0 + 0.5 * size; }
  double cy() const { return y0 + 0.5 * size; }
};

struct Stamp {
  std::vector<StampPixel> pixels;
  int groups = 1;
  std::array<int, 3> group_channel{1, 1, 1};  // Bayer channel of each group (0 R, 1 G, 2 B)
  int peak_x = 0, peak_y = 0;                 // brightest pixel, full-sensor grid
  int half_px = 0;                            // window half-size around the peak, pixels
  bool saturated = false;
  int bad_px = 0;                             // hot pixels / cosmic-ray hits left out
  BayerMode mode = BayerMode::kPerChannel;
};

struct StampOptions {
  BayerMode mode = BayerMode::kPerChannel;
  int half_px = 4;           // window (2 h + 1)² centred on the peak pixel: ±3.4σ at σ = 1.16 px
  int annulus_px = 3;        // background ring outside the window, width in pixels
  NoiseModel noise;
};

// Cuts the window around the peak pixel (window-local coordinates of the
// frame) and estimates each channel's background from a 3σ-clipped mean of a
// ring outside it. Throws InputError if the frame's gain or size is invalid.
Stamp ExtractStamp(const detector::Frame& frame, int peak_x, int peak_y, const StampOptions& options);

// How the two fits are solved: the built-in Levenberg–Marquardt on the
// analytic gradient and Fisher matrix (default, ≈ 10 µs a star), or Ceres
// (the reference: the same model and optimum, ≈ 10× slower).
enum class FitSolver { kNative, kCeres };

struct CentroidOptions {
  CentroidMethod method = CentroidMethod::kGaussMl;
  double psf_sigma_px = 1.2;  // first guess of the PSF width (IWCoG weight width)
  int max_iterations = 50;
  FitSolver solver = FitSolver::kNative;
};

struct CentroidEstimate {
  bool ok = false;
  std::string message;            // why it failed, empty when ok
  double x_px = 0, y_px = 0;      // full-sensor continuous coordinates
  Eigen::Matrix2d cov_px2 = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
  double flux_e = 0;              // total star electrons (sum over groups of the fitted flux × share)
  double sigma_px = 0;            // fitted PSF width (fits), else the second moment
  int iterations = 0;
};

// Runs the chosen estimator on a stamp. The fits start from IWCoG.
CentroidEstimate EstimateCentroid(const Stamp& stamp, const CentroidOptions& options);

// Per-group flux ratios used for gain normalisation of CoG/IWCoG: every group
// rescaled to the mean flux per pixel (exposed for tests).
std::array<double, 3> GroupNormalisation(const Stamp& stamp);

// Noise-free fraction of a round Gaussian PSF (width sigma_px, centre x, y)
// falling in [x0, x1] × [y0, y1] (exposed for the analytic S-curve and tests).
double GaussianPixelFraction(double x_px, double y_px, double sigma_px, double x0, double x1,
                             double y0, double y1);

// First-moment (eq. 2.33) bias of a noise-free pixel-integrated round
// Gaussian of width sigma_px in a (2 half_px + 1)-pixel window centred on the
// pixel that contains the star, as a function of the true offset from that
// pixel's centre, phase_px ∈ [−0.5, 0.5): the analytic S-curve with window
// truncation (docs/references.md: the S-curve bias). Separable, so 1-D.
// pedestal_ratio = (per-pixel background not subtracted) / (star electrons):
// a pedestal adds to the denominator only and pulls the moment towards the
// window centre. phase_y_px sets the fraction of the star inside the window rows.
double AnalyticMomentBiasPx(double phase_px, double sigma_px, int half_px,
                            double phase_y_px = 0.0, double pedestal_ratio = 0.0);

// The infinite-window Poisson-summation form, for comparison:
// b(x₀) = Σ_k (−1)^k/(πk) e^{−2π²σ²k²} sin(2πk x₀).
double AnalyticMomentBiasInfinitePx(double phase_px, double sigma_px);

// A pixel whose excess over the background, v, is far above its noise and
// sharper than any PSF: more than 4× the excess of each of its 8 neighbours
// and more than `same_ratio`× that of each of the 4 same-colour pixels 2 px
// away ((±2, 0), (0, ±2): the same filter on any Bayer mosaic). The first
// test alone would take the peak of a very red or blue star for a hot pixel
// (an R pixel's 8 neighbours are G and B, which see little of it); the
// second cannot be fooled by colour: a PSF of σ ≥ 0.9 px puts ≥ 20 % of its
// peak into a pixel 2 px away.
template <typename Excess>
inline bool IsSharpPixel(const Excess& excess, int x, int y, int width, int height, double v, double same_ratio) {
  double brightest = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx || dy) brightest = std::max(brightest, excess(x + dx, y + dy));
    }
  }
  if (v <= 4.0 * brightest) return false;
  double same = 0;
  if (x >= 2) same = std::max(same, excess(x - 2, y));
  if (y >= 2) same = std::max(same, excess(x, y - 2));
  if (x + 2 < width) same = std::max(same, excess(x + 2, y));
  if (y + 2 < height) same = std::max(same, excess(x, y + 2));
  return v > same_ratio * same;
}

}  // namespace starsim::calib
