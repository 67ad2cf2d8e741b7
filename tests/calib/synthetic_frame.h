// Synthetic frames for the centroiding tests (tests/calib/synthetic_frame.h).
//
// Deliberately independent of detector/detector_model: the noise here is
// exactly the model the Cramér–Rao bound assumes (Poisson signal + background,
// Gaussian read noise, rounding to DN), so a test compares an estimator with
// its bound, not with whatever the full detector chain adds.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/random.h"
#include "detector/frame.h"
#include "optics/psf.h"
#include "core/spectrum.h"

namespace starsim::calib::testing {

struct SynthStar {
  double x_px = 0, y_px = 0;       // full-sensor coordinates
  std::array<double, 3> star_e{};  // as StarTruth::expected_e
};

struct SynthCamera {
  int width_px = 32, height_px = 32;  // window
  int origin_x_px = 0, origin_y_px = 0;
  detector::BayerPattern bayer = detector::BayerPattern::kGRBG;
  int adc_bits = 12;
  double gain_dn_per_e = 0.5, black_level_dn = 100, read_noise_e = 5.0;
  std::array<double, 3> background_e{};  // per pixel of each channel
  bool noise = true;
};

// The default camera of scenarios/default_sky.yaml: σ ≈ 1.15 px (20 µm
// defocus at F/2 plus diffraction), solar-colour star and sky at 22 V
// mag/arcsec² plus 12 e⁻ of dark current in 1 s.
inline std::array<optics::BivariateNormal, 3> DefaultPsfShape() {
  const auto wl = starsim::EffectiveWavelengthNm(starsim::StarPhotonIrradiance(0.0, 0.65),
                                                starsim::QuantumEfficiency::Default());
  return optics::GaussianPsfFromDefocus(20e-6, 2.0, 2.2e-6, wl, 0.0);
}

// Electrons per channel for a solar-colour star of V magnitude in 1 s.
inline std::array<double, 3> DefaultStarElectrons(double v_mag) {
  const double area = M_PI * 3e-3 * 3e-3;
  return starsim::ElectronRatePerChannel(starsim::StarPhotonIrradiance(v_mag, 0.65),
                                        starsim::QuantumEfficiency::Default(), area, 0.85);
}

inline std::array<double, 3> DefaultBackgroundElectrons() {
  const double pixel_arcsec = 2.2e-6 / 12e-3 * 206264.806;
  const double v_per_px = 22.0 - 2.5 * std::log10(pixel_arcsec * pixel_arcsec);
  auto sky = DefaultStarElectrons(v_per_px);
  for (double& e : sky) e += 12.0;
  return sky;
}

inline detector::Frame MakeFrame(const optics::Psf& psf, const SynthCamera& cam, const std::vector<SynthStar>& stars,
                                 uint64_t seed, uint64_t trial,
                                 std::vector<double>* mean_out = nullptr) {
  std::vector<double> mean(static_cast<size_t>(cam.width_px) * cam.height_px, 0.0);
  detector::Frame f;
  f.meta.bayer = cam.bayer;
  f.meta.origin_x_px = cam.origin_x_px;
  f.meta.origin_y_px = cam.origin_y_px;
  for (int y = 0; y < cam.height_px; ++y) {
    for (int x = 0; x < cam.width_px; ++x) {
      mean[y * cam.width_px + x] = cam.background_e[static_cast<int>(f.ChannelOf(x, y))];
    }
  }
  for (const SynthStar& s : stars) {
    for (int c = 0; c < 3; ++c) {
      const optics::PsfStamp st = psf.Render(s.x_px, s.y_px, c);
      for (int j = 0; j < st.height; ++j) {
        for (int i = 0; i < st.width; ++i) {
          const int x = st.x0 + i - cam.origin_x_px, y = st.y0 + j - cam.origin_y_px;
          if (x < 0 || y < 0 || x >= cam.width_px || y >= cam.height_px) continue;
          if (static_cast<int>(f.ChannelOf(x, y)) != c) continue;
          mean[y * cam.width_px + x] += s.star_e[c] * st.fraction[j * st.width + i];
        }
      }
    }
  }
  if (mean_out) *mean_out = mean;
  f.dn = Image<uint16_t>(cam.width_px, cam.height_px);
  f.meta.adc_bits = cam.adc_bits;
  f.meta.gain_dn_per_e = cam.gain_dn_per_e;
  f.meta.black_level_dn = cam.black_level_dn;
  f.meta.sensor_width_px = cam.origin_x_px + cam.width_px;
  f.meta.sensor_height_px = cam.origin_y_px + cam.height_px;
  const CounterRng shot(seed, Stream::kShotNoise), read(seed, Stream::kReadNoise);
  const double max_dn = (1 << cam.adc_bits) - 1;
  for (int y = 0; y < cam.height_px; ++y) {
    for (int x = 0; x < cam.width_px; ++x) {
      const uint64_t pixel = static_cast<uint64_t>(y + cam.origin_y_px) * 1000003ull + (x + cam.origin_x_px);
      double e = mean[y * cam.width_px + x];
      if (cam.noise) {
        e = static_cast<double>(shot.At(trial, 0, pixel).Poisson(e)) + cam.read_noise_e * read.At(trial, 0, pixel).Normal();
      }
      const double dn = std::round(cam.black_level_dn + cam.gain_dn_per_e * e);
      f.dn.at(x, y) = static_cast<uint16_t>(std::clamp(dn, 0.0, max_dn));
    }
  }
  return f;
}

}  // namespace starsim::calib::testing
