#include "optics/psf.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/errors.h"

namespace starsim::optics {
namespace {

// Φ(b) − Φ(a) for the standard normal, accurate in both tails.
double NormalMass(double a, double b) {
  if (a > 0.0) return 0.5 * (std::erfc(a / M_SQRT2) - std::erfc(b / M_SQRT2));
  if (b < 0.0) return 0.5 * (std::erfc(-b / M_SQRT2) - std::erfc(-a / M_SQRT2));
  return 0.5 * (std::erf(b / M_SQRT2) - std::erf(a / M_SQRT2));
}

// 20-point Gauss–Legendre nodes and weights on [−1, 1].
constexpr std::array<double, 10> kGlNodes = {
    0.0765265211334973, 0.2277858511416451, 0.3737060887154195, 0.5108670019508271,
    0.6360536807265150, 0.7463319064601508, 0.8391169718222188, 0.9122344282513259,
    0.9639719272779138, 0.9931285991850949};
constexpr std::array<double, 10> kGlWeights = {
    0.1527533871307258, 0.1491729864726037, 0.1420961093183820, 0.1316886384491766,
    0.1181945319615184, 0.1019301198172404, 0.0832767415767048, 0.0626720483341091,
    0.0406014298003869, 0.0176140071391521};

}  // namespace

double PsfStamp::Sum() const { return std::accumulate(fraction.begin(), fraction.end(), 0.0); }

GaussianPsf::GaussianPsf(const std::array<BivariateNormal, 3>& shape) : shape_(shape) {
  for (const auto& s : shape_) {
    STARSIM_CHECK(s.sigma_x_px > 0 && s.sigma_y_px > 0 && std::fabs(s.rho) < 1.0);
  }
}

double GaussianPsf::PixelIntegral(const BivariateNormal& s, double mx, double my, double x0,
                                  double x1, double y0, double y1) {
  if (s.rho == 0.0) {
    return NormalMass((x0 - mx) / s.sigma_x_px, (x1 - mx) / s.sigma_x_px) *
           NormalMass((y0 - my) / s.sigma_y_px, (y1 - my) / s.sigma_y_px);
  }
  // y | x ~ N(my + ρ σy/σx (x − mx), σy² (1 − ρ²)).
  const double cond_sigma = s.sigma_y_px * std::sqrt(1.0 - s.rho * s.rho);
  const double slope = s.rho * s.sigma_y_px / s.sigma_x_px;
  const double half = 0.5 * (x1 - x0), mid = 0.5 * (x1 + x0);
  double sum = 0.0;
  for (int k = 0; k < 10; ++k) {
    for (double sign : {-1.0, 1.0}) {
      const double x = mid + sign * half * kGlNodes[k];
      const double u = (x - mx) / s.sigma_x_px;
      const double density = std::exp(-0.5 * u * u) / (std::sqrt(2.0 * M_PI) * s.sigma_x_px);
      const double cm = my + slope * (x - mx);
      sum += kGlWeights[k] * density * NormalMass((y0 - cm) / cond_sigma, (y1 - cm) / cond_sigma);
    }
  }
  return sum * half;
}

PsfStamp GaussianPsf::Render(double x_px, double y_px, int channel) const {
  const BivariateNormal& s = shape_[channel];
  // 6.2 σ holds all but 1e-9 of a 2-D normal's mass along each axis.
  const double rx = 6.2 * s.sigma_x_px, ry = 6.2 * s.sigma_y_px;
  PsfStamp stamp;
  stamp.x0 = static_cast<int>(std::floor(x_px - rx));
  stamp.y0 = static_cast<int>(std::floor(y_px - ry));
  stamp.width = static_cast<int>(std::floor(x_px + rx)) - stamp.x0 + 1;
  stamp.height = static_cast<int>(std::floor(y_px + ry)) - stamp.y0 + 1;
  stamp.fraction.resize(static_cast<size_t>(stamp.width) * stamp.height);
  if (s.rho == 0.0) {
    // Separable: the pixel mass is the product of the 1-D masses.
    std::vector<double> mass_x(stamp.width), mass_y(stamp.height);
    for (int i = 0; i < stamp.width; ++i) {
      mass_x[i] = NormalMass((stamp.x0 + i - x_px) / s.sigma_x_px, (stamp.x0 + i + 1 - x_px) / s.sigma_x_px);
    }
    for (int j = 0; j < stamp.height; ++j) {
      mass_y[j] = NormalMass((stamp.y0 + j - y_px) / s.sigma_y_px, (stamp.y0 + j + 1 - y_px) / s.sigma_y_px);
    }
    for (int j = 0; j < stamp.height; ++j) {
      for (int i = 0; i < stamp.width; ++i) {
        stamp.fraction[static_cast<size_t>(j) * stamp.width + i] = mass_x[i] * mass_y[j];
      }
    }
    return stamp;
  }
  for (int j = 0; j < stamp.height; ++j) {
    const double py0 = stamp.y0 + j;
    for (int i = 0; i < stamp.width; ++i) {
      const double px0 = stamp.x0 + i;
      stamp.fraction[static_cast<size_t>(j) * stamp.width + i] =
          PixelIntegral(s, x_px, y_px, px0, px0 + 1.0, py0, py0 + 1.0);
    }
  }
  return stamp;
}

double GaussianPsf::SupportRadiusPx() const {
  double r = 0.0;
  for (const auto& s : shape_) r = std::max({r, 6.2 * s.sigma_x_px, 6.2 * s.sigma_y_px});
  return r;
}

std::array<BivariateNormal, 3> GaussianPsfFromDefocus(double defocus_m, double f_number,
                                                      double pitch_m,
                                                      const std::array<double, 3>& wavelength_nm,
                                                      double extra_sigma_px) {
  std::array<BivariateNormal, 3> out;
  const double geometric_sigma_m = std::fabs(defocus_m) / (4.0 * f_number);
  for (int c = 0; c < 3; ++c) {
    const double diffraction_sigma_m = 0.42 * wavelength_nm[c] * 1e-9 * f_number;
    const double sigma_px =
        std::sqrt(std::pow(geometric_sigma_m / pitch_m, 2) +
                  std::pow(diffraction_sigma_m / pitch_m, 2) + extra_sigma_px * extra_sigma_px);
    out[c] = {sigma_px, sigma_px, 0.0};
  }
  return out;
}

}  // namespace starsim::optics
