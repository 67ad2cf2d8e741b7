// The 13-parameter lens model of Dzamba (2009) section 4.2.2, fitted to the
// PSF survey (calib/lens_calibration.h; docs/lens_survey.md).
//
// Parameters (SI inside): source misalignment L_x, L_y (pinhole offset in the
// collimator's focal plane, m); Seidel coefficients W040, W131, W222, W220,
// W311 (m of optical path, optics/seidel.h conventions); detector orientation
// Φ_I, Θ_I, Ψ_I (rad; C_SI = Rz(Ψ) Ry(Θ) Rx(Φ), detector → sensor frame) and
// position I_x, I_y, I_z (m; I_z along the boresight away from the lens,
// measured from the paraxial focal plane, so the design focus is I_z < 0).
//
// Forward model of one image (the same physics as sim/lens_rig.h, written
// independently):
//   beam b = normalise(L_x / f_c, L_y / f_c, 1) in the platform-zero frame;
//   d = Rz(roll)ᵀ Ry(yaw)ᵀ Rx(pitch)ᵀ b in the sensor (lens) frame;
//   ideal image p = f (d_x, d_y) / d_z, H = |p| / r_corner;
//   distorted p_d = p (1 + 2 F# W311 H³ / |p|) (the W311 tilt, Δr = 2 F# W311 H³);
//   chief ray q = (p_d, f) meets the detector plane (through I + (0, 0, f),
//   normal C_SI e_z) at X = s q, s = n·(I + f e_z) / n·q; its pixel position
//   is the principal pixel (W/2, H/2) + (C_SI e_x, C_SI e_y)·(X − I − f e_z) / pitch;
//   local defocus W020 = (f² / (D − f) − (s − 1) f) / (8 F#²) (D the source
//   distance, ∞ when collimated): the detector tilt and I_z make it vary
//   over the field.
// The measured statistic is predicted by the same estimator: the noiseless
// polychromatic Fourier-optics stamp (the lamp's equal-electron wavelength
// nodes per channel, optics/seidel.h pupil sampling) at the predicted chief
// ray, fitted by calib/psf_survey's BVN fit in the measured image's window,
// gives the predicted (μx, μy, σx, σy, ρ); the residual is whitened by the
// measured covariance plus the platform's angle noise mapped to pixels.
// Stage 1 fits the geometry (L, W311, Ψ_I, I_x, I_y) to the centroids with
// the chief ray alone; stage 2 fits all 13 to all five statistics (Ceres
// Levenberg–Marquardt, analytic chain rule over the four local wavefront
// coefficients, finite differences of the stamp fit for those four).
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calib/psf_survey.h"
#include "detector/bayer.h"
#include "optics/seidel.h"
#include "core/spectrum.h"

namespace starsim::calib {

enum LensParam {
  kLx = 0, kLy, kW040, kW131, kW222, kW220, kW311, kPhiI, kThetaI, kPsiI, kIx, kIy, kIz, kLensParamCount
};
const char* LensParamName(int i);   // "L_x", ...
const char* LensParamUnit(int i);   // report unit: "mm", "um", "deg"
double LensParamReportScale(int i); // SI → report unit

using LensParams = std::array<double, kLensParamCount>;

// Wavelength nodes of one Bayer channel: equal-electron bins of lamp × QE.
struct SpectralNodes {
  std::array<std::vector<double>, 3> wavelength_m;
  std::array<std::vector<double>, 3> weight;  // sums to the channel's electrons / green's
};
SpectralNodes EqualElectronNodes(const Spectrum& lamp_photons, const QuantumEfficiency& qe,
                                 int per_channel);

// What is known about the rig and the lens by design (not fitted).
struct LensSurveyOptics {
  double focal_length_m = 12e-3;
  double f_number = 2.0;
  double pitch_m = 2.2e-6;
  int width_px = 2592, height_px = 1944;
  double source_distance_m = std::numeric_limits<double>::infinity();  // ∞: collimated
  double collimator_focal_length_m = 0.5;  // turns L into an angle
  double obscuration = 0.0, vignetting = 0.0;  // pupil (optics/seidel.h)
  detector::BayerPattern bayer = detector::BayerPattern::kGRBG;
  int samples_per_pixel = 6;               // Fourier grid dx = pitch / s (Q ≥ 2 at 400 nm)
  int grid_n = 120;                        // FFT size (20 px across at s = 6)
  SpectralNodes nodes;
  double platform_noise_rad = 0.002 * M_PI / 180;  // 1σ per joint (section 4.2.1)
  double CornerRadiusM() const;
};

struct ChiefRay {
  bool ok = false;
  double x_px = 0, y_px = 0;   // full-sensor continuous coordinates
  double h = 0;                // normalised field height
  double azimuth_rad = 0;      // radial direction on the detector, from +x towards +y
  double w020_m = 0;           // local defocus
};
ChiefRay PredictChiefRay(const LensSurveyOptics& o, const LensParams& p, const PlatformAngles& a);

// The local wavefront: W = a ρ² + b ρ⁴ + c ρ³ cos φ + d ρ² cos² φ (φ from
// the radial direction), a = W020 + W220 H², b = W040, c = W131 H, d = W222 H².
struct LocalWavefront {
  double a_m = 0, b_m = 0, c_m = 0, d_m = 0;
};
LocalWavefront LocalWavefrontOf(const LensParams& p, const ChiefRay& r);

// Noiseless per-pixel electrons (per green electron) of the polychromatic
// stamp in `window` for a chief ray at (x, y); fast (cached FFT plans and
// pupil masks, thread safe), sampled exactly as optics::MonochromaticPsf.
void RenderLensStamp(const LensSurveyOptics& o, const LocalWavefront& w, double h, double azimuth_rad,
                     double x_px, double y_px, const PixelWindow& window, WindowPixels* out);

// The statistic the survey measures, predicted: BVN fit of the noiseless stamp.
BvnFit PredictBvn(const LensSurveyOptics& o, const LensParams& p, const PlatformAngles& a, const PixelWindow& window,
                  const BvnFit* start);

// What FitLensModel compares with a measurement: (μx, μy) of the stamp at
// the predicted chief ray, (σx, σy, ρ) of the stamp rendered where the
// measured spot lies (the pixel phase matters to the fitted shape).
Eigen::Matrix<double, 5, 1> PredictMeasurement(const LensSurveyOptics& o, const LensParams& p, const PlatformAngles& a,
                                               const PixelWindow& window, const BvnFit& measured, bool* ok = nullptr);

struct LensCalibrationOptions {
  LensParams initial{};     // start: design values (zero misalignment and aberrations, design focus)
  std::array<bool, kLensParamCount> fixed{};  // held at `initial`
  int max_iterations = 30;
  int threads = 0;
  double mismatch_px = 5.0; // centroid residual after stage 1 that flags an angle record as mismatched
  bool shape_stage = true;  // false: geometry (stage 1) only
};

struct LensCalibrationResult {
  LensParams value{};
  LensParams sigma{};       // 1σ from the Ceres covariance, scaled by sqrt(χ²/dof) when > 1
  Eigen::MatrixXd correlation;
  std::vector<double> singular_values;        // of the whitened, column-normalised Jacobian
  std::vector<std::string> weak_directions;   // right singular vectors of the smallest values
  std::array<bool, kLensParamCount> identifiable{};
  std::string identifiability_note;
  double chi2 = 0;
  int dof = 0;
  int images_used = 0, mismatched = 0, iterations = 0;
  double stage1_s = 0, stage2_s = 0;
  // Per image used: residuals (measured − predicted) of (μx, μy, σx, σy, ρ).
  std::vector<int> used_index;
  std::vector<std::array<double, 5>> residual;
  std::vector<std::array<double, 5>> predicted;
};

// Fits the model to the ok records (records flagged kMismatchedAngles on the
// way). Throws InputError when fewer ok images remain than parameters.
LensCalibrationResult FitLensModel(const LensSurveyOptics& o, std::vector<SurveyRecord>* records,
                                   const LensCalibrationOptions& options);

}  // namespace starsim::calib
