// The Cramér–Rao bound on a star's centroid (calib/cramer_rao.h).
//
// For the raw Bayer mosaic, pixel i of colour c(i) has the mean
//     μ_i = N_c(i) F_c(i),i(x, y) + b_c(i),
// with F the pixel-integrated PSF of that channel (optics/psf.h), N_c the
// star's electrons "as if every pixel had filter c" and b_c the background
// (sky + dark) per pixel. With Poisson signal + background and Gaussian read
// noise (plus ADC quantisation, 1/(12 g²) e⁻²), the Fisher information is
//     I_jk = Σ_i (∂μ_i/∂θ_j)(∂μ_i/∂θ_k) / (μ_i + σ_r² + 1/(12 g²))
// (Mortensen et al. 2010, docs/references.md), θ = (x, y, N_c for each channel with
// light). The channel fluxes are nuisance parameters: the centroid bound is
// the (x, y) block of I⁻¹. The background and the PSF shape are taken as
// known (a background from a large ring, a calibrated PSF).
//
// The detection SNR of a star is its matched-filter SNR
//     SNR² = Σ_i (μ_i − b_i)² / var_i,
// the amplitude's Fisher SNR with shape and position known.
#pragma once

#include <array>

#include <Eigen/Core>

#include "detector/bayer.h"
#include "optics/psf.h"

namespace starsim::calib {

struct CrbRequest {
  double x_px = 0, y_px = 0;                 // full-sensor continuous coordinates
  std::array<double, 3> star_e{};            // R, G, B: as in sim StarTruth::expected_e
  std::array<double, 3> background_e{};      // per pixel of each channel (sky + dark)
  double read_noise_e = 5.0;
  double gain_dn_per_e = 0.5;                // for the quantisation variance; <= 0 ignores it
  detector::BayerPattern bayer = detector::BayerPattern::kGRBG;
  bool flux_known = false;                   // true: N_c are not estimated (a lower bound)
  // Uncalibrated fixed pattern treated as noise (averaged over sensor
  // positions): an additive per-pixel variance (DSNU² t²) and the PRNU
  // fraction, whose variance is (prnu · signal)². Zero: a calibrated sensor.
  double fixed_pattern_var_e2 = 0.0;
  double prnu_fraction = 0.0;
};

struct CrbResult {
  Eigen::Matrix2d cov_px2 = Eigen::Matrix2d::Zero();  // bound on the (x, y) covariance
  double sigma_x_px = 0, sigma_y_px = 0;
  double snr = 0;                                     // matched-filter SNR (see above)
};

// Throws InputError on non-finite or negative inputs.
CrbResult CentroidCramerRao(const optics::Psf& psf, const CrbRequest& request);

}  // namespace starsim::calib
