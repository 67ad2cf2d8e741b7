// Synthetic PSF stamps for the PSF-fit test and benchmark: a star rendered
// by any optics::Psf on a GRBG mosaic, in electrons, with Poisson shot noise
// and Gaussian read noise (counter-based, so every trial is reproducible).
#pragma once

#include <array>
#include <cmath>

#include "calib/centroid.h"
#include "core/random.h"
#include "detector/bayer.h"
#include "optics/psf.h"

namespace starsim::calib::testing {

constexpr double kReadNoiseE = 2.0, kBackgroundE = 20.0, kBv = 0.65;
// Channel shares of a solar-colour star's electrons (default QE), R, G, B.
constexpr std::array<double, 3> kShare = {0.30, 0.45, 0.25};

// The noise-free stamp geometry around (x, y): a (2h + 1)² window on the
// peak pixel, groups = Bayer channels, and the mean signal per pixel.
inline Stamp MeanStamp(const optics::Psf& psf, double x, double y, double total_e, int h) {
  Stamp s;
  s.groups = 3;
  s.group_channel = {0, 1, 2};
  s.peak_x = static_cast<int>(std::floor(x)), s.peak_y = static_cast<int>(std::floor(y));
  s.half_px = h;
  std::array<optics::PsfStamp, 3> st;
  for (int c = 0; c < 3; ++c) st[c] = psf.RenderStar(x, y, c, kBv);
  for (int py = s.peak_y - h; py <= s.peak_y + h; ++py) {
    for (int px = s.peak_x - h; px <= s.peak_x + h; ++px) {
      StampPixel p;
      p.x0 = px, p.y0 = py;
      p.group = static_cast<int>(detector::ChannelAt(detector::BayerPattern::kGRBG, px, py));
      const optics::PsfStamp& t = st[p.group];
      const double f = t.fraction[static_cast<size_t>(py - t.y0) * t.width + (px - t.x0)];
      p.signal_e = total_e * kShare[p.group] * f + kBackgroundE;
      p.background_e = kBackgroundE;
      p.read_var_e2 = kReadNoiseE * kReadNoiseE;
      s.pixels.push_back(p);
    }
  }
  return s;
}

inline Stamp Noisy(const Stamp& mean, uint64_t trial) {
  Stamp s = mean;
  const CounterRng rng(21, Stream::kShotNoise);
  for (size_t i = 0; i < s.pixels.size(); ++i) {
    auto d = rng.At(trial, 0, i);
    s.pixels[i].signal_e = static_cast<double>(d.Poisson(mean.pixels[i].signal_e)) + kReadNoiseE * d.Normal();
  }
  return s;
}

// Matched-filter SNR of the mean stamp (calib/cramer_rao.h's definition).
inline double Snr(const Stamp& mean) {
  double s2 = 0;
  for (const StampPixel& p : mean.pixels) s2 += std::pow(p.signal_e - p.background_e, 2) / (p.signal_e + p.read_var_e2);
  return std::sqrt(s2);
}

// The total electrons that give the stamp at (x, y) the matched-filter SNR.
inline double TotalForSnr(const optics::Psf& psf, double x, double y, double snr) {
  double lo = 1, hi = 1e8;
  for (int it = 0; it < 60; ++it) {
    const double mid = std::sqrt(lo * hi);
    (Snr(MeanStamp(psf, x, y, mid, 4)) < snr ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

}  // namespace starsim::calib::testing
