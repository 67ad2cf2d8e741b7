// An independent Fourier-optics PSF for tests (not the renderer's code).
//
// Textbook scalar diffraction (Goodman, "Introduction to Fourier Optics",
// ch. 6; Hopkins' wavefront, Dzamba 2009 Table 4.1):
//   pupil      P(u) = 1 inside the clear aperture (|u| ≤ 1, |u| ≥ ε), 0 outside,
//   wavefront  W(H, ρ, φ) = W020 ρ² + W040 ρ⁴ + W131 H ρ³ cos φ
//                          + W222 H² ρ² cos² φ + W220 H² ρ²   (W311 is the chief ray),
//   amplitude  A(x) = ∫ P(u) exp(i 2π W / λ) exp(−i 2π u·x / (2 λ F#)) du,
//   intensity  I = |A|², normalised by the unobscured pupil's area π so that
//              ∫ I = 1 for a clear pupil (Parseval),
//   channel    I_c = Σ_λ w_λ I_λ with w_λ ∝ n_star(λ) QE_c(λ) Δλ,
//   pixel      ePSF = I ∗ box(pitch): OTF × sinc(π f_x p) sinc(π f_y p).
// Discretisation chosen here, independently of optics/seidel.cc: double
// precision; the image plane sampled at dx = pitch / s with s the smallest
// integer giving λ_min F# / dx ≥ 2 (so I is band-limited and sampled without
// aliasing); a field of L pixels (the amplitude is periodic in L: the halo
// beyond L/2 aliases in); every pupil sample weighted by its area inside the
// aperture from 8 × 8 sub-samples where the edge crosses it; wavelength
// quadrature in uniform bins of `bin_nm` (node = the bin's weighted mean λ).
// The ePSF at the star's sub-pixel offset comes from the shift theorem, so
// every phase is exact (no interpolation).
#pragma once

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "optics/psf.h"
#include "core/spectrum.h"

namespace starsim::testing {

struct ReferenceLens {
  double w020_m = 0, w040_m = 0, w131_m = 0, w222_m = 0, w220_m = 0;
  double obscuration = 0;
  double f_number = 2.0, pitch_m = 2.2e-6;
};

struct Wavelengths {
  std::vector<double> lambda_m, weight;  // weights sum to 1
};

// Quadrature nodes for a star of colour b_v in channel c: uniform bins of
// bin_nm over the 2-nm spectrum grid, each node at its bin's weighted mean.
inline Wavelengths ChannelWavelengths(const starsim::QuantumEfficiency& qe, int c, double b_v, double bin_nm) {
  const starsim::Spectrum star = starsim::StarPhotonIrradiance(0.0, b_v);
  Wavelengths out;
  double total = 0;
  const int per_bin = std::max(1, static_cast<int>(std::lround(bin_nm / starsim::WavelengthGrid::kStepNm)));
  for (int i0 = 0; i0 < starsim::WavelengthGrid::kCount; i0 += per_bin) {
    double w = 0, wl = 0;
    for (int i = i0; i < std::min(i0 + per_bin, starsim::WavelengthGrid::kCount); ++i) {
      const double e = star[i] * qe.channel[c][i];
      w += e, wl += e * starsim::WavelengthGrid::WavelengthNm(i);
    }
    if (w <= 0) continue;
    out.lambda_m.push_back(wl / w * 1e-9);
    out.weight.push_back(w);
    total += w;
  }
  for (double& w : out.weight) w /= total;
  return out;
}

// Drops nodes with weight < tiny (and renormalises): the far tails of a band
// carry ≲ 1e-4 of the light and change the PSF by far less than that.
inline Wavelengths Trimmed(Wavelengths w, double tiny) {
  Wavelengths out;
  double total = 0;
  for (size_t k = 0; k < w.weight.size(); ++k) {
    if (w.weight[k] < tiny) continue;
    out.lambda_m.push_back(w.lambda_m[k]);
    out.weight.push_back(w.weight[k]);
    total += w.weight[k];
  }
  for (double& x : out.weight) x /= total;
  return out;
}

// The polychromatic intensity on an N × N grid (N = L s), chief ray at index
// (N/2, N/2), sample dx = pitch / s; values are fractions of the light per sample.
struct ReferenceIntensity {
  int n = 0, s = 0;
  std::vector<double> value;
};

inline ReferenceIntensity PolychromaticIntensity(const ReferenceLens& lens, double h, double azimuth_rad,
                                                 const Wavelengths& wl, int field_px) {
  const double lambda_min = *std::min_element(wl.lambda_m.begin(), wl.lambda_m.end());
  ReferenceIntensity out;
  out.s = static_cast<int>(std::ceil(2.0 * lens.pitch_m / (lambda_min * lens.f_number)));
  out.n = field_px * out.s;
  const int n = out.n;
  const double dx = lens.pitch_m / out.s;
  out.value.assign(static_cast<size_t>(n) * n, 0.0);
  std::vector<std::complex<double>> buf(static_cast<size_t>(n) * n);
  fftw_plan plan = fftw_plan_dft_2d(n, n, reinterpret_cast<fftw_complex*>(buf.data()),
                                    reinterpret_cast<fftw_complex*>(buf.data()), FFTW_FORWARD, FFTW_ESTIMATE);
  const double ct = std::cos(azimuth_rad), st = std::sin(azimuth_rad);
  for (size_t k = 0; k < wl.lambda_m.size(); ++k) {
    const double lambda = wl.lambda_m[k];
    // Pupil radius in samples: the DFT's image period L = n dx is λ F# (n / D_samples).
    const double radius = 0.5 * n * dx / (lambda * lens.f_number);
    std::fill(buf.begin(), buf.end(), 0.0);
    const int reach = static_cast<int>(radius) + 2;
    for (int j = -reach; j <= reach; ++j) {
      for (int i = -reach; i <= reach; ++i) {
        double area = 0;
        const double r = std::hypot(i, j) / radius, edge = 0.75 / radius;
        const bool crosses = std::fabs(r - 1) < edge || (lens.obscuration > 0 && std::fabs(r - lens.obscuration) < edge);
        if (!crosses) {
          area = (r <= 1 && r >= lens.obscuration) ? 1.0 : 0.0;
        } else {
          for (int b = 0; b < 8; ++b)
            for (int a = 0; a < 8; ++a) {
              const double rr = std::hypot(i + (a + 0.5) / 8 - 0.5, j + (b + 0.5) / 8 - 0.5) / radius;
              area += (rr <= 1 && rr >= lens.obscuration) ? 1.0 / 64 : 0.0;
            }
        }
        if (area == 0) continue;
        const double ux = i / radius, uy = j / radius;
        const double rho2 = ux * ux + uy * uy, rc = ux * ct + uy * st;  // ρ² and ρ cos φ
        const double w = lens.w020_m * rho2 + lens.w040_m * rho2 * rho2 + lens.w131_m * h * rho2 * rc +
                         lens.w222_m * h * h * rc * rc + lens.w220_m * h * h * rho2;
        // Pupil index (i, j) at DFT index (i mod n): the image's chief ray at index 0.
        buf[static_cast<size_t>((j + n) % n) * n + (i + n) % n] = area * std::polar(1.0, 2 * M_PI * w / lambda);
      }
    }
    fftw_execute(plan);
    // |DFT|² sums to n² Σ|p|²; the continuous pupil's area is π radius² samples.
    const double norm = wl.weight[k] / (static_cast<double>(n) * n * M_PI * radius * radius);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::complex<double> a = buf[static_cast<size_t>((j + n / 2) % n) * n + (i + n / 2) % n];
        out.value[static_cast<size_t>(j) * n + i] += norm * std::norm(a);
      }
  }
  fftw_destroy_plan(plan);
  return out;
}

// The ePSF (intensity ∗ pixel box) evaluated at d + (δx, δy) for offsets d on
// the grid (chief ray at N/2), by the shift theorem: exact for the sampled,
// band-limited intensity, at any sub-pixel δ. Values: fractions per pixel.
inline std::vector<double> ShiftedEpsf(const ReferenceIntensity& in, double pitch_m, double dx_px, double dy_px) {
  const int n = in.n, s = in.s;
  std::vector<std::complex<double>> buf(in.value.begin(), in.value.end());
  auto* z = reinterpret_cast<fftw_complex*>(buf.data());
  fftw_plan fwd = fftw_plan_dft_2d(n, n, z, z, FFTW_FORWARD, FFTW_ESTIMATE);
  fftw_plan inv = fftw_plan_dft_2d(n, n, z, z, FFTW_BACKWARD, FFTW_ESTIMATE);
  fftw_execute(fwd);
  (void)pitch_m;
  auto freq = [&](int k) { return (k <= n / 2 ? k : k - n) / static_cast<double>(n) * s; };  // cycles per pixel
  auto sinc = [](double x) { return x == 0 ? 1.0 : std::sin(x) / x; };
  for (int ky = 0; ky < n; ++ky) {
    const double fy = freq(ky);
    for (int kx = 0; kx < n; ++kx) {
      const double fx = freq(kx);
      // Box of one pixel (s samples: the sum of s² samples' worth of area),
      // and the shift g(x) → g(x + δ): multiply by exp(+i 2π f·δ).
      const double box = sinc(M_PI * fx) * sinc(M_PI * fy) * s * s;
      buf[static_cast<size_t>(ky) * n + kx] *= box * std::polar(1.0, 2 * M_PI * (fx * dx_px + fy * dy_px)) / (double(n) * n);
    }
  }
  fftw_execute(inv);
  fftw_destroy_plan(fwd);
  fftw_destroy_plan(inv);
  std::vector<double> out(buf.size());
  for (size_t q = 0; q < buf.size(); ++q) out[q] = buf[q].real();
  return out;
}

// The reference stamp of a star whose chief ray is at (x_px, y_px), on the
// pixels of `like` (same x0, y0, width, height).
inline optics::PsfStamp ReferenceStamp(const ReferenceIntensity& in, double pitch_m, double x_px, double y_px,
                                       const optics::PsfStamp& like) {
  // Pixel (i, j) is centred at offset d = (i + 0.5 − x, j + 0.5 − y) = m + δ
  // with m integer and δ the same for every pixel.
  const double dx = 0.5 - (x_px - std::floor(x_px)), dy = 0.5 - (y_px - std::floor(y_px));
  const std::vector<double> e = ShiftedEpsf(in, pitch_m, dx, dy);
  optics::PsfStamp out = like;
  const int n = in.n, s = in.s, fx = static_cast<int>(std::floor(x_px)), fy = static_cast<int>(std::floor(y_px));
  for (int j = 0; j < like.height; ++j)
    for (int i = 0; i < like.width; ++i) {
      const int mx = like.x0 + i - fx, my = like.y0 + j - fy;
      const int gx = n / 2 + mx * s, gy = n / 2 + my * s;
      out.fraction[static_cast<size_t>(j) * like.width + i] =
          (gx >= 0 && gx < n && gy >= 0 && gy < n) ? e[static_cast<size_t>(gy) * n + gx] : 0.0;
    }
  return out;
}

}  // namespace starsim::testing
