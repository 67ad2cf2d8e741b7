// A star's pixel-integrated PSF near one field point, sampled for fitting
// (optics/sampled_epsf.h).
//
// Per Bayer channel, the cubic B-spline coefficients c_ij of the ePSF (the
// fraction of the channel's electrons in a pixel whose centre is offset
// d = pixel centre − chief ray from the star), on a grid of s samples per
// pixel: sample (i, j) at d = ((i − H)/s, (j − H)/s). The ePSF and its
// gradient at any d are then
//     e(d) = Σ_ab c_ab β₃(s d_x − a) β₃(s d_y − b),
// with β₃ the cubic B-spline (Unser 1999): smooth (C²) in the star position,
// as a Newton-type fit needs. The PSF shape is taken as constant over the
// fit (a star moves < 1 px; the field changes H by < 1e-3 over that).
#pragma once

#include <array>
#include <vector>

namespace starsim::optics {

struct SampledEpsf {
  int samples_per_px = 0;  // s
  int half_samples = 0;    // H: coefficients at −H … H on both axes
  std::array<std::vector<float>, 3> coeff;  // per channel, (2H + 1)², rows along y; empty: no model

  // The ePSF of channel c at offset (dx, dy) px and its gradient ∂e/∂d;
  // zero (and a zero gradient) where the 4 × 4 coefficients leave the grid.
  double Value(int c, double dx_px, double dy_px, double* de_ddx, double* de_ddy) const;
  // The largest |d| (each axis) at which Value is defined.
  double ReachPx() const { return samples_per_px > 0 ? (half_samples - 2.0) / samples_per_px : 0.0; }
};

// The coefficients of an ePSF given as samples (the same layout), in place:
// the separable cubic B-spline prefilter with mirror boundaries (Unser 1999,
// pole √3 − 2). Use for sampled or empirical PSFs (ePSF).
void PrefilterCubicBSpline(int n, std::vector<float>* samples);

}  // namespace starsim::optics
