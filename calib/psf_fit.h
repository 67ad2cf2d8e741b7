// PSF-matched centroiding (calib/psf_fit.h; issue 21, docs/centroiding.md).
//
// A Poisson maximum-likelihood fit of a star's position, flux and background
// with a *given* PSF: for pixel i of flux group g(i) (the Bayer channel c(i)
// in BayerMode::kPerChannel, docs of calib/centroid.h),
//     μ_i = N_g e_c(d_i) + b_g,   d_i = (centre of pixel i) − (x, y),
// e_c the channel's ePSF at the star's colour (optics/sampled_epsf.h), N_g
// the star's electrons as if every pixel had filter c, b_g the background per
// pixel. Read noise as the shifted Poisson d + σ_r² ~ Poisson(μ + σ_r²), as in
// the Gaussian ML fit (calib/centroid.h). (x, y) is the chief ray: where the
// model PSF is anchored (under coma not the light's centroid).
//
// The PSF comes from any source as a LocalPsfSource: the true Seidel lens
// (optics::SeidelPsf::LocalEpsf), a SeidelPsf of the coefficients `calibrate
// lens` recovered, an ePSF sampled from any optics::Psf (SampleEpsf), or one
// built from frames (PrefilterCubicBSpline on its samples).
//
// Solver: Fisher scoring with Levenberg–Marquardt damping (the Poisson
// Fisher matrix I = Σ ∇μ∇μᵀ/(μ + σ_r²) is the expected Hessian), to
// |Δx|, |Δy| < 1e-6 px. The covariance is I⁻¹ at the estimate; the
// Cramér–Rao bound (PsfFitCramerRao) is the same matrix at the truth.
#pragma once

#include <array>
#include <functional>
#include <string>

#include <Eigen/Core>

#include "calib/centroid.h"
#include "optics/psf.h"
#include "optics/sampled_epsf.h"

namespace starsim::calib {

using LocalPsfSource = std::function<optics::SampledEpsf(double x_px, double y_px)>;

// The ePSF of any optics::Psf near (x_px, y_px) for a star of colour b_v:
// s × s sub-pixel phases rendered, assembled on the fine grid, prefiltered.
// s² renders per channel: for PSFs without a faster local form.
optics::SampledEpsf SampleEpsf(const optics::Psf& psf, double x_px, double y_px, double b_v, int samples_per_px,
                               int half_px);

struct PsfFitOptions {
  bool fit_background = true;  // one background per group; false: the stamp's ring estimate, held
  int max_iterations = 30;
};

struct PsfFitResult {
  bool ok = false;
  std::string message;  // why it failed, empty when ok
  double x_px = 0, y_px = 0;
  Eigen::Matrix2d cov_px2 = Eigen::Matrix2d::Zero();  // I⁻¹ (x, y) block at the estimate
  std::array<double, 3> flux_e{}, background_e{};     // per group
  int iterations = 0;
  double deviance = 0;  // Poisson deviance of the shifted data at the estimate (≈ χ², dof = pixels − params)
};

// Fits the stamp (kPerChannel or kGreenOnly; a binned stamp is refused)
// starting from (x0_px, y0_px), e.g. the IWCoG estimate.
PsfFitResult FitPsf(const Stamp& stamp, const optics::SampledEpsf& psf, double x0_px, double y0_px,
                    const PsfFitOptions& options = {});

// The Cramér–Rao bound on (x, y) for the same model and parameters at the
// truth (flux and, with fit_background, background per group as nuisance).
struct PsfTruth {
  double x_px = 0, y_px = 0;
  std::array<double, 3> flux_e{}, background_e{};  // per group
};
Eigen::Matrix2d PsfFitCramerRao(const Stamp& geometry, const optics::SampledEpsf& psf, const PsfTruth& truth,
                                bool fit_background = true);

}  // namespace starsim::calib
