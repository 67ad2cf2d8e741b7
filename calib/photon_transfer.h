// Photon transfer analysis in the manner of EMVA 1288 (calib/photon_transfer.h).
//
// From stacks of flat and dark frames of one camera — simulated or captured —
// it measures, per Bayer channel, the camera's linear model (EMVA 1288
// release 3.1/4.0 "Linear"; Dzamba 2009 eq. 3.1 with A folded into K):
//
//   μ_y = μ_y.dark + K μ_e                 mean signal, DN
//   σ²_y = K² σ²_d + σ²_q + K (μ_y − μ_y.dark)   temporal variance, DN²
//
//   system gain K      slope of σ²_y − σ²_y.dark against μ_y − μ_y.dark,
//                      weighted least squares through the origin over the
//                      levels below 70% of saturation (EMVA); weights
//                      1/Var(σ̂²) with Var(σ̂²) = 2σ⁴/(N − 1)
//   read noise σ_r     √((σ²_y.dark − 1/12)/K² − μ_dark.e): the EMVA dark
//                      noise σ_d minus the dark current's own shot noise
//   dark current       slope of μ_y.dark against exposure time / K
//   DSNU               spatial σ of the averaged dark stack, its temporal
//                      residual σ²/L removed (EMVA s_y.dark), / K; hot pixels
//                      (> 8 robust σ above the median) counted and excluded
//   PRNU               √(s²_y − s²_y.dark)/(μ_y − μ_y.dark) of the averaged
//                      flat stack nearest 50% of saturation
//   saturation         (μ_y − μ_y.dark)/K at the level of largest variance
//
// Temporal variances come from differences of consecutive frames
// (var(A − B)/2), which cancel every fixed pattern. Each result carries its
// standard error from the data (regression residual-free: propagated from
// the variance of the variance estimates), so a test can compare a recovered
// value with the configured truth at a stated number of standard errors.
#pragma once

#include <string>
#include <vector>

#include "detector/frame.h"

namespace starsim::calib {

struct PhotonTransferInput {
  // Flats at one exposure time and increasing illumination, dark to
  // saturation (>= 10 levels); each level >= 2 frames.
  std::vector<std::vector<detector::Frame>> flat_levels;
  // Darks at the flats' exposure time (>= 2 frames; more improve DSNU).
  std::vector<detector::Frame> dark_at_flat_exposure;
  // Darks at >= 3 exposure times for the dark current (each >= 2 frames).
  std::vector<std::vector<detector::Frame>> dark_series;
};

struct PtcPoint {
  double mean_dn = 0;      // μ_y − μ_y.dark
  double variance_dn2 = 0; // σ²_y − σ²_y.dark
  double mean_se = 0, variance_se = 0;
  bool in_fit = false;
};

struct ChannelPhotonTransfer {
  std::string channel;  // "R", "G", "B"
  int64_t pixels = 0;   // per frame, after masking
  double gain_dn_per_e = 0, gain_se = 0;
  double read_noise_e = 0, read_noise_se = 0;
  double dark_noise_e = 0;  // EMVA σ_d (read + dark shot at the flat exposure)
  double dark_current_e_per_s = 0, dark_current_se = 0;
  double black_level_dn = 0;  // intercept of the dark series
  double dsnu_e = 0, dsnu_se = 0;  // at the flats' exposure (EMVA DSNU_1288)
  double dsnu_e_per_s = 0, dsnu_per_s_se = 0;  // from the longest dark exposure
  double prnu_fraction = 0, prnu_se = 0;
  double saturation_capacity_e = 0;  // NaN when the flats never saturated this channel
  int64_t hot_pixels = 0;
  std::vector<int32_t> hot_pixel_indices;  // y · width + x in the frame
  std::vector<PtcPoint> points;
};

struct PhotonTransferResult {
  double flat_exposure_s = 0;
  std::vector<ChannelPhotonTransfer> channels;
};

// Throws InputError for inconsistent stacks (sizes, Bayer phase, exposure
// times, too few levels or frames).
PhotonTransferResult AnalysePhotonTransfer(const PhotonTransferInput& input);

// ptc.csv (the curve), ptc.json (the results with standard errors) and
// ptc.png (variance against mean per channel with the fitted lines) in dir.
void WritePhotonTransferReport(const PhotonTransferResult& result, const std::string& dir);

}  // namespace starsim::calib
