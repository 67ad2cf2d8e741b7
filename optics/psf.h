// Point-spread functions integrated over pixels (optics/psf.h).
//
// A Psf turns a point source at a continuous image position into the
// fraction of its electrons that each pixel receives: a stamp. The sum of a
// stamp is the enclosed fraction (1 up to truncation far below 1e-4 for the
// Gaussian). The Seidel wavefront PSF (optics/seidel.h) implements the same
// interface; its stamps hold >= 99.5% (the rest is the diffraction halo).
//
// GaussianPsf is the bivariate normal of Dzamba (2009) eqs. 4.4–4.6
//     f(x, y) = A exp(−z / (2 (1 − ρ²))),
//     z = (x−μx)²/σx² + (y−μy)²/σy² − 2ρ (x−μx)(y−μy)/(σx σy),
//     A = 1 / (2π σx σy √(1 − ρ²)),
// integrated exactly over each pixel square: in closed form with erf when
// ρ = 0, otherwise as ∫ φ(x) [Φ(b(x)) − Φ(a(x))] dx over the pixel (the
// conditional normal in y given x) by 20-point Gauss–Legendre, which is exact
// to ~1e-12 of the flux for σ ≥ 0.3 px.
//
// Its width from the optics (GaussianPsfFromDefocus): a detector displaced by
// Δz from focus sees the pupil as a uniform disc of diameter Δz / N (N the
// f-number), whose per-axis standard deviation is Δz / (4 N); diffraction adds
// the Gaussian approximation of the Airy core, σ = 0.42 λ N (per channel
// effective wavelength); the two add in quadrature.
#pragma once

#include <array>
#include <vector>

namespace starsim::optics {

struct PsfStamp {
  int x0 = 0, y0 = 0;            // top-left pixel of the stamp on the image grid
  int width = 0, height = 0;
  std::vector<double> fraction;  // row-major, fraction of the source's electrons per pixel
  double Sum() const;
};

class Psf {
 public:
  virtual ~Psf() = default;
  // Fraction of a source at (x_px, y_px) landing in each pixel, for Bayer
  // channel `channel` (0 = R, 1 = G, 2 = B).
  virtual PsfStamp Render(double x_px, double y_px, int channel) const = 0;
  // The same for a star of colour B−V (the spectrum weights the wavelengths of
  // a polychromatic PSF); PSFs that do not depend on colour ignore it.
  virtual PsfStamp RenderStar(double x_px, double y_px, int channel, double b_v) const {
    (void)b_v;
    return Render(x_px, y_px, channel);
  }
  // Radius beyond which the PSF carries < 1e-9 of the flux, pixels.
  virtual double SupportRadiusPx() const = 0;
};

struct BivariateNormal {
  double sigma_x_px = 1.0;
  double sigma_y_px = 1.0;
  double rho = 0.0;  // correlation coefficient, |ρ| < 1
};

class GaussianPsf final : public Psf {
 public:
  // One shape per channel (R, G, B).
  explicit GaussianPsf(const std::array<BivariateNormal, 3>& shape);

  PsfStamp Render(double x_px, double y_px, int channel) const override;
  double SupportRadiusPx() const override;
  const BivariateNormal& shape(int channel) const { return shape_[channel]; }

  // Fraction of a BVN centred at (mx, my) that falls in [x0, x1] x [y0, y1].
  static double PixelIntegral(const BivariateNormal& s, double mx, double my, double x0,
                              double x1, double y0, double y1);

 private:
  std::array<BivariateNormal, 3> shape_;
};

// σ per channel from defocus and diffraction (see file comment). An extra
// Gaussian blur (e.g. jitter) adds in quadrature.
std::array<BivariateNormal, 3> GaussianPsfFromDefocus(double defocus_m, double f_number,
                                                      double pitch_m,
                                                      const std::array<double, 3>& wavelength_nm,
                                                      double extra_sigma_px);

}  // namespace starsim::optics
