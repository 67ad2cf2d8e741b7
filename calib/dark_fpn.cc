#include "calib/dark_fpn.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/parallel.h"
#include "detector/bayer.h"

namespace starsim::calib {

namespace {

using detector::Frame;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void CheckSameGeometry(const Frame& f, int width, int height, const char* what) {
  if (f.width() != width || f.height() != height) {
    throw InputError("detector calibration", what, "frames differ in size",
                     std::to_string(f.width()) + "x" + std::to_string(f.height()),
                     std::to_string(width) + "x" + std::to_string(height) + " like the dark reference");
  }
}

// A flat must see the dark reference's pixels through the same colour
// filters (Bayer phase) at the same exposure (dark current scales with it).
void CheckMatchesDark(const Frame& f, const detector::FrameMetadata& dark, double dark_exposure_s) {
  const auto phase = [](const detector::FrameMetadata& m) {
    return std::string(detector::BayerPatternName(m.bayer)) + " at origin (" + std::to_string(m.origin_x_px) + ", " +
           std::to_string(m.origin_y_px) + ")";
  };
  if (f.meta.bayer != dark.bayer || f.meta.origin_x_px != dark.origin_x_px || f.meta.origin_y_px != dark.origin_y_px) {
    throw InputError("detector calibration", "flat frames", "Bayer phase or window differs from the darks",
                     phase(f.meta), phase(dark));
  }
  if (std::fabs(f.meta.exposure_s - dark_exposure_s) > 1e-9 * std::max(1.0, dark_exposure_s)) {
    throw InputError("detector calibration", "flat frames", "exposure differs from the dark reference's",
                     FormatValue(f.meta.exposure_s) + " s", FormatValue(dark_exposure_s) + " s (take darks at the flats' exposure)");
  }
  int64_t saturated = 0;
  const double saturation_dn = f.SaturationDn();
  for (uint16_t v : f.dn.data) saturated += v >= saturation_dn;
  if (saturated > static_cast<int64_t>(f.dn.data.size() / 1000)) {
    throw InputError("detector calibration", "flat frames", "saturated pixels", std::to_string(saturated),
                     "<= 0.1% of the frame (lower the illumination or the exposure)");
  }
}

constexpr double kSlopeScale = 32768.0;  // m_i codes per unit

uint16_t Encode(double v, double scale, int64_t* clipped) {
  const double c = std::nearbyint(v * scale);
  if (c < 0 || c > 65535) ++*clipped;
  return static_cast<uint16_t>(std::clamp(c, 0.0, 65535.0));
}

}  // namespace

double OpticalBlackMeanDn(const Frame& f) {
  const detector::OpticalBlackBorder b = detector::OpticalBlackOf(f.meta);
  if (b.Empty()) return kNaN;
  const int sw = f.meta.sensor_width_px > 0 ? f.meta.sensor_width_px : f.width();
  const int sh = f.meta.sensor_height_px > 0 ? f.meta.sensor_height_px : f.height();
  double sum = 0;
  int64_t n = 0;
  for (int y = 0; y < f.height(); ++y) {
    for (int x = 0; x < f.width(); ++x) {
      const int sx = x + f.meta.origin_x_px, sy = y + f.meta.origin_y_px;
      if (b.Contains(sx, sy, sw, sh)) sum += f.dn.at(x, y), ++n;
    }
  }
  return n > 0 ? sum / static_cast<double>(n) : kNaN;
}

double DarkReference::ShiftFor(double frame_ob_mean_dn) const {
  return std::isfinite(frame_ob_mean_dn) && std::isfinite(ob_mean_dn) ? frame_ob_mean_dn - ob_mean_dn : 0.0;
}

double DarkReference::DarkAt(int x, int y, double frame_ob_mean_dn) const { return dark_dn.at(x, y) + ShiftFor(frame_ob_mean_dn); }

DarkReferenceBuilder::DarkReferenceBuilder(DarkReferenceOptions options) : options_(options) {}

void DarkReferenceBuilder::Add(const Frame& dark) {
  if (frames_ == 0) {
    width_ = dark.width(), height_ = dark.height();
    exposure_s_ = dark.meta.exposure_s, temperature_c_ = dark.meta.temperature_c;
    geometry_ = dark.meta;
    sum_.assign(static_cast<size_t>(width_) * height_, 0.0);
    sum2_.assign(sum_.size(), 0.0);
  }
  CheckSameGeometry(dark, width_, height_, "dark frames");
  if (std::fabs(dark.meta.exposure_s - exposure_s_) > 1e-9 * std::max(1.0, exposure_s_)) {
    throw InputError("detector calibration", "dark frames", "darks of one reference differ in exposure time",
                     FormatValue(dark.meta.exposure_s), FormatValue(exposure_s_) + " s");
  }
  ParallelFor(static_cast<int64_t>(sum_.size()), 0, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const double v = dark.dn.data[i];
      sum_[i] += v, sum2_[i] += v * v;
    }
  });
  ob_sum_ += OpticalBlackMeanDn(dark);
  ++frames_;
  if (options_.sigma_clip) kept_.push_back(dark);
}

DarkReference DarkReferenceBuilder::Finish() const {
  if (frames_ < 2) {
    throw InputError("detector calibration", "dark frames", "too few dark frames", std::to_string(frames_), ">= 2 (the thesis used 100)");
  }
  DarkReference ref;
  ref.frames = frames_;
  ref.geometry = geometry_;
  ref.exposure_s = exposure_s_;
  ref.temperature_c = temperature_c_;
  ref.ob_mean_dn = ob_sum_ / frames_;
  ref.dark_dn = Image<float>(width_, height_);
  for (size_t i = 0; i < sum_.size(); ++i) {
    const double mean = sum_[i] / frames_;
    if (!options_.sigma_clip) {
      ref.dark_dn.data[i] = static_cast<float>(mean);
      continue;
    }
    const double sd = std::sqrt(std::max(0.0, sum2_[i] / frames_ - mean * mean));
    double s = 0;
    int n = 0;
    for (const Frame& f : kept_) {
      const double v = f.dn.data[i];
      if (std::fabs(v - mean) <= options_.clip_sigma * sd || sd == 0) s += v, ++n;
    }
    ref.dark_dn.data[i] = static_cast<float>(n > 0 ? s / n : mean);
  }
  return ref;
}

Image<double> SameColourBoxMean(const Image<double>& v, const detector::FrameMetadata& g, int window_px, int threads,
                                const std::vector<uint8_t>* exclude) {
  const int w = v.width, h = v.height, half = window_px / 2;
  // The four Bayer planes (local x, y parities) each get an integral image;
  // a pixel's window mean sums the planes of its colour (two for green).
  struct Plane {
    int px, py, pw, ph;
    detector::Channel colour;
    std::vector<double> sum;   // (pw + 1) × (ph + 1)
    std::vector<int32_t> count;  // of excluded pixels, only with a mask
  };
  std::vector<Plane> planes;
  for (int py = 0; py < 2; ++py) {
    for (int px = 0; px < 2; ++px) {
      Plane p{px, py, (w - px + 1) / 2, (h - py + 1) / 2, detector::ChannelAt(g.bayer, px + g.origin_x_px, py + g.origin_y_px), {}, {}};
      if (p.pw > 0 && p.ph > 0) planes.push_back(std::move(p));
    }
  }
  ParallelFor(static_cast<int64_t>(planes.size()), threads, [&](int64_t b, int64_t e) {
    for (int64_t k = b; k < e; ++k) {
      Plane& p = planes[k];
      const size_t stride = static_cast<size_t>(p.pw) + 1;
      p.sum.assign(stride * (p.ph + 1), 0.0);
      if (exclude) p.count.assign(p.sum.size(), 0);
      for (int j = 0; j < p.ph; ++j) {
        double row = 0;
        int32_t row_n = 0;
        for (int i = 0; i < p.pw; ++i) {
          const size_t at = static_cast<size_t>(p.py + 2 * j) * w + p.px + 2 * i;
          const bool out = exclude && (*exclude)[at];
          row += out ? 0.0 : v.data[at];
          p.sum[(j + 1) * stride + i + 1] = p.sum[j * stride + i + 1] + row;
          if (exclude) {
            row_n += out;
            p.count[(j + 1) * stride + i + 1] = p.count[j * stride + i + 1] + row_n;
          }
        }
      }
    }
  });
  Image<double> out(w, h);
  ParallelFor(h, threads, [&](int64_t y0, int64_t y1) {
    for (int y = static_cast<int>(y0); y < y1; ++y) {
      const int ya = std::max(0, y - half), yb = std::min(h - 1, y + half);
      for (int x = 0; x < w; ++x) {
        const int xa = std::max(0, x - half), xb = std::min(w - 1, x + half);
        const detector::Channel c = detector::ChannelAt(g.bayer, x + g.origin_x_px, y + g.origin_y_px);
        double s = 0;
        int64_t n = 0;
        for (const Plane& p : planes) {
          if (p.colour != c) continue;
          // Plane indices i with px + 2 i in [xa, xb].
          const int i0 = (xa - p.px + 1) >> 1, i1 = (xb - p.px) >> 1, j0 = (ya - p.py + 1) >> 1, j1 = (yb - p.py) >> 1;
          if (i1 < i0 || j1 < j0) continue;
          const size_t stride = static_cast<size_t>(p.pw) + 1;
          const size_t a = (j1 + 1) * stride + i1 + 1, b = j0 * stride + i1 + 1, c2 = (j1 + 1) * stride + i0, d = j0 * stride + i0;
          s += p.sum[a] - p.sum[b] - p.sum[c2] + p.sum[d];
          n += static_cast<int64_t>(i1 - i0 + 1) * (j1 - j0 + 1);
          if (exclude) n -= p.count[a] - p.count[b] - p.count[c2] + p.count[d];
        }
        out.at(x, y) = n > 0 ? s / static_cast<double>(n) : 0.0;
      }
    }
  });
  return out;
}

FpnEstimator::FpnEstimator(const DarkReference& dark, FpnOptions options) : dark_(dark), options_(options) {
  if (options_.window_px < 3 || options_.window_px % 2 == 0 || options_.window_px > 1001) {
    throw InputError("detector calibration", "window_px", "must be odd", std::to_string(options_.window_px), "odd in [3, 1001]");
  }
  if (!std::isfinite(options_.outlier_p) || options_.outlier_p <= 0) {
    throw InputError("detector calibration", "outlier_p", "out of range", FormatValue(options_.outlier_p), "(0, inf)");
  }
}

void FpnEstimator::AddConfiguration(const std::vector<Frame>& frames) {
  if (frames.empty()) throw InputError("detector calibration", "flat frames", "a configuration without frames", "0", ">= 1");
  const int w = dark_.dark_dn.width, h = dark_.dark_dn.height;
  for (const Frame& f : frames) {
    CheckSameGeometry(f, w, h, "flat frames");
    CheckMatchesDark(f, dark_.geometry, dark_.exposure_s);
  }
  if (slopes_.empty()) e_tilde_scale_ = 65535.0 / frames.front().MaxDn();
  if (defect_.empty()) defect_.assign(static_cast<size_t>(w) * h, 0);
  const double saturation_dn = frames.front().SaturationDn(), inv_n2 = 1.0 / static_cast<double>(frames.size());
  // The dark of eq. 3.5 is the reference moved by each frame's optical-black
  // shift (DarkAt); the mean shift comes out of the pixel loop.
  double mean_shift = 0;
  for (const Frame& f : frames) mean_shift += dark_.ShiftFor(OpticalBlackMeanDn(f)) * inv_n2;
  Image<double>& e = e_scratch_;
  e.width = w, e.height = h;
  e.data.resize(static_cast<size_t>(w) * h);
  ParallelFor(h, options_.threads, [&](int64_t y0, int64_t y1) {
    for (size_t i = static_cast<size_t>(y0) * w; i < static_cast<size_t>(y1) * w; ++i) {
      double sum = 0;
      bool full = false;
      for (const Frame& f : frames) {
        const uint16_t dn = f.dn.data[i];
        sum += dn;
        full = full || dn >= saturation_dn;
      }
      e.data[i] = sum * inv_n2 - dark_.dark_dn.data[i] - mean_shift;  // eq. 3.5
      if (full) defect_[i] = 1;  // a full well measures no gain
    }
  });
  // eq. 3.8 over the pixels with a measurable gain: a full well next door
  // would bias the window mean of all its W² neighbours.
  const Image<double> e_tilde = SameColourBoxMean(e, dark_.geometry, options_.window_px, options_.threads, &defect_);
  std::vector<uint16_t> m(e.data.size()), et(e.data.size());
  std::vector<int64_t> clipped_rows(static_cast<size_t>(h), 0);
  ParallelFor(h, options_.threads, [&](int64_t y0, int64_t y1) {
    for (int64_t y = y0; y < y1; ++y) {
      int64_t ignored = 0;
      for (size_t i = static_cast<size_t>(y) * w; i < static_cast<size_t>(y + 1) * w; ++i) {
        m[i] = Encode(e_tilde.data[i] > 0 ? e.data[i] / e_tilde.data[i] : 1.0, kSlopeScale, &clipped_rows[y]);  // eq. 3.10
        et[i] = Encode(e_tilde.data[i], e_tilde_scale_, &ignored);
      }
    }
  });
  int64_t clipped = 0;
  for (int64_t c : clipped_rows) clipped += c;
  clipped_ += clipped;
  slopes_.push_back(std::move(m));
  e_tilde_.push_back(std::move(et));
}

Image<float> FpnEstimator::Finish(std::vector<uint16_t>* kept_per_pixel) const {
  const size_t n1 = slopes_.size();
  if (n1 < 2) {
    throw InputError("detector calibration", "flat configurations", "too few card positions", std::to_string(n1),
                     ">= 2 (the thesis used 56)");
  }
  const double change = MedianIlluminationChange();
  if (change < options_.min_illumination_change) {
    throw InputError("detector calibration", "flat configurations",
                     "the illumination hardly changes between card positions, so fixed illumination structure "
                     "cannot be told from pixel gain (section 3.4.1); move the camera or card between positions",
                     FormatValue(change) + " median relative change",
                     ">= " + FormatValue(options_.min_illumination_change));
  }
  const int w = dark_.dark_dn.width, h = dark_.dark_dn.height;
  const size_t n = static_cast<size_t>(w) * h;
  std::vector<double> mean(n, 0.0), sd(n, 0.0);
  ParallelFor(static_cast<int64_t>(n), options_.threads, [&](int64_t i0, int64_t i1) {
    for (int64_t i = i0; i < i1; ++i) {
      double s = 0, s2 = 0;
      for (const auto& m : slopes_) s += m[i];
      const double mu = s / static_cast<double>(n1);  // eq. 3.9
      for (const auto& m : slopes_) s2 += (m[i] - mu) * (m[i] - mu);
      mean[i] = mu / kSlopeScale;
      sd[i] = std::sqrt(s2 / static_cast<double>(n1 - 1)) / kSlopeScale;  // eq. 3.11
    }
  });
  double sigma_bar = 0;
  int64_t good = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!IsDefect(i)) sigma_bar += sd[i], ++good;
  }
  sigma_bar /= static_cast<double>(std::max<int64_t>(1, good));
  Image<float> k_hat(w, h);
  if (kept_per_pixel) kept_per_pixel->assign(n, 0);
  const double limit = options_.outlier_p * sigma_bar;
  ParallelFor(static_cast<int64_t>(n), options_.threads, [&](int64_t i0, int64_t i1) {
    for (int64_t i = i0; i < i1; ++i) {
      double s = 0;
      int kept = 0;
      for (const auto& code : slopes_) {
        const double m = code[i] / kSlopeScale;
        if (std::fabs(m - mean[i]) <= limit) s += m, ++kept;  // eq. 3.12
      }
      k_hat.data[i] = defect_[i] ? 1.0f : static_cast<float>(kept > 0 ? s / kept : mean[i]);  // eq. 3.13
      if (kept_per_pixel) (*kept_per_pixel)[i] = static_cast<uint16_t>(kept);
    }
  });
  return k_hat;
}

int64_t FpnEstimator::DefectCount() const {
  int64_t n = 0;
  for (uint8_t d : defect_) n += d;
  return n;
}

double FpnEstimator::MedianIlluminationChange() const {
  const double n1 = static_cast<double>(e_tilde_.size());
  const size_t n = e_tilde_.front().size();
  // Every 7th pixel is plenty for a median and keeps this cheap.
  std::vector<double> change;
  change.reserve(n / 7 + 1);
  for (size_t i = 0; i < n; i += 7) {
    double s = 0, s2 = 0;
    for (const auto& et : e_tilde_) s += et[i], s2 += static_cast<double>(et[i]) * et[i];
    const double mu = s / n1, var = std::max(0.0, (s2 - n1 * mu * mu) / (n1 - 1));
    if (mu > 0) change.push_back(std::sqrt(var) / mu);
  }
  if (change.empty()) return 0;
  std::nth_element(change.begin(), change.begin() + change.size() / 2, change.end());
  return change[change.size() / 2];
}

IlluminationCheck::Pixel FpnEstimator::PixelPoints(int x, int y, double sigma_m, double k_hat) const {
  IlluminationCheck::Pixel p;
  p.x = x, p.y = y, p.sigma_m = sigma_m, p.k_hat = k_hat;
  const size_t i = static_cast<size_t>(y) * dark_.dark_dn.width + x;
  for (size_t c = 0; c < slopes_.size(); ++c) {
    const double et = e_tilde_[c][i] / e_tilde_scale_;
    p.e_tilde_dn.push_back(et);
    p.e_dn.push_back(et * slopes_[c][i] / kSlopeScale);
  }
  return p;
}

IlluminationCheck FpnEstimator::CheckIllumination(const Image<float>& k_hat) const {
  IlluminationCheck out;
  if (slopes_.size() < 2) return out;
  out.median_illumination_change = MedianIlluminationChange();
  const int w = dark_.dark_dn.width, h = dark_.dark_dn.height, half = options_.window_px / 2;
  const double n1 = static_cast<double>(slopes_.size());
  double best = INFINITY, worst = -INFINITY, sum = 0;
  int bx = 0, by = 0, wx = 0, wy = 0;
  int64_t count = 0;
  for (int y = half; y < h - half; ++y) {
    for (int x = half; x < w - half; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (IsDefect(i)) continue;
      double s = 0, s2 = 0;
      for (const auto& m : slopes_) s += m[i], s2 += static_cast<double>(m[i]) * m[i];
      const double mu = s / n1, sd = std::sqrt(std::max(0.0, (s2 - n1 * mu * mu) / (n1 - 1))) / kSlopeScale;
      sum += sd, ++count;
      if (sd < best) best = sd, bx = x, by = y;
      if (sd > worst) worst = sd, wx = x, wy = y;
    }
  }
  out.sigma_bar = count > 0 ? sum / static_cast<double>(count) : 0;
  out.strongest = PixelPoints(bx, by, best, k_hat.at(bx, by));
  out.weakest = PixelPoints(wx, wy, worst, k_hat.at(wx, wy));
  return out;
}

int SameColourWindowCount(const detector::FrameMetadata& g, int width, int height, int x, int y, int window_px) {
  const int half = window_px / 2;
  const detector::Channel c = detector::ChannelAt(g.bayer, x + g.origin_x_px, y + g.origin_y_px);
  int n = 0;
  for (int v = std::max(0, y - half); v <= std::min(height - 1, y + half); ++v) {
    for (int u = std::max(0, x - half); u <= std::min(width - 1, x + half); ++u) {
      n += detector::ChannelAt(g.bayer, u + g.origin_x_px, v + g.origin_y_px) == c;
    }
  }
  return n;
}

void GainFloorSums::Add(double k, double light_e, double dark_e, const GainFloorNoise& nz) {
  const double g = nz.gain_dn_per_e, r2 = nz.read_noise_e * nz.read_noise_e, signal_dn = g * k * light_e;
  flat_var += (g * g * (k * light_e + dark_e + r2) + 1.0 / 12) / nz.frames_per_position / (signal_dn * signal_dn);
  inv_signal += 1 / signal_dn;
  ++positions;
}

double GainFloorVariance(const GainFloorSums& s, double dark_e, int window_pixels, const GainFloorNoise& nz) {
  const double g = nz.gain_dn_per_e, r2 = nz.read_noise_e * nz.read_noise_e, n1 = s.positions, nw = window_pixels;
  const double dark_var_dn = (g * g * (dark_e + r2) + 1.0 / 12) / nz.dark_frames;
  return (1 - 1 / nw) * (s.flat_var + dark_var_dn * s.inv_signal * s.inv_signal) / (n1 * n1) +
         nz.prnu_fraction * nz.prnu_fraction / nw;
}

Image<float> CorrectFrame(const Frame& f, const DarkReference& dark, const Image<float>& k_hat, bool pin_negative) {
  CheckSameGeometry(f, k_hat.width, k_hat.height, "frame to correct");
  const double ob = OpticalBlackMeanDn(f);
  Image<float> out(f.width(), f.height());
  for (int y = 0; y < f.height(); ++y) {
    for (int x = 0; x < f.width(); ++x) {
      double v = (f.dn.at(x, y) - dark.DarkAt(x, y, ob)) / k_hat.at(x, y);  // eq. 3.2
      if (pin_negative) v = std::max(0.0, v);
      out.at(x, y) = static_cast<float>(v);
    }
  }
  return out;
}

Frame CorrectedFrame(const Frame& f, const DarkReference& dark, const Image<float>& k_hat) {
  const Image<float> c = CorrectFrame(f, dark, k_hat);
  Frame out;
  out.meta = f.meta;
  out.meta.extra["calibration"] = "dark and Healey-Kondepudy gain corrected (eq. 3.2)";
  out.dn = Image<uint16_t>(f.width(), f.height());
  const double max_dn = f.MaxDn();
  for (size_t i = 0; i < c.data.size(); ++i) {
    out.dn.data[i] = static_cast<uint16_t>(std::clamp(std::nearbyint(c.data[i] + f.meta.black_level_dn), 0.0, max_dn));
  }
  return out;
}

std::vector<WindowVariation> WindowedVariation(const Image<double>& image, const detector::FrameMetadata& g,
                                               int window_px) {
  Image<double> squares(image.width, image.height);
  for (size_t i = 0; i < image.data.size(); ++i) squares.data[i] = image.data[i] * image.data[i];
  const Image<double> mean = SameColourBoxMean(image, g, window_px);
  const Image<double> mean_sq = SameColourBoxMean(squares, g, window_px);
  std::vector<double> sum(detector::kNumChannels, 0), sum2(detector::kNumChannels, 0);
  std::vector<int64_t> n(detector::kNumChannels, 0);
  const int half = window_px / 2;
  for (int y = half; y < image.height - half; ++y) {
    for (int x = half; x < image.width - half; ++x) {
      const int c = static_cast<int>(detector::ChannelAt(g.bayer, x + g.origin_x_px, y + g.origin_y_px));
      const double sigma = std::sqrt(std::max(0.0, mean_sq.at(x, y) - mean.at(x, y) * mean.at(x, y)));  // eq. 3.14
      sum[c] += sigma, sum2[c] += sigma * sigma, ++n[c];
    }
  }
  std::vector<WindowVariation> out;
  for (int c = 0; c < detector::kNumChannels; ++c) {
    if (n[c] < 2) continue;
    const double count = static_cast<double>(n[c]), m = sum[c] / count;
    out.push_back({std::string(detector::ChannelName(static_cast<detector::Channel>(c))), m,
                   std::sqrt(std::max(0.0, (sum2[c] - count * m * m) / (count - 1)))});
  }
  return out;
}

double CompactCalibration::Dark(size_t i) const {
  if (dark[i] < 255) return dark_base_dn + dark_step_dn * dark[i];
  const auto it = std::lower_bound(dark_exceptions.begin(), dark_exceptions.end(), std::pair<uint32_t, float>{static_cast<uint32_t>(i), -INFINITY});
  return it != dark_exceptions.end() && it->first == i ? it->second : dark_base_dn + dark_step_dn * 255;
}

double CompactCalibration::Gain(size_t i) const {
  return gain_bytes == 1 ? 1.0 + (static_cast<double>(gain[i]) - 128.0) / 1024.0
                         : 1.0 + (static_cast<double>(gain[i]) - 32768.0) / 262144.0;
}

CompactCalibration Compact(const DarkReference& dark, const Image<float>& k_hat, double dark_step_dn, int gain_bytes) {
  if (gain_bytes != 1 && gain_bytes != 2) {
    throw InputError("detector calibration", "gain_bytes", "out of range", std::to_string(gain_bytes), "1 or 2");
  }
  if (!(dark_step_dn > 0)) throw InputError("detector calibration", "dark_step_dn", "out of range", FormatValue(dark_step_dn), "(0, inf)");
  CompactCalibration c;
  c.width = dark.dark_dn.width, c.height = dark.dark_dn.height;
  c.dark_step_dn = dark_step_dn;
  c.gain_bytes = gain_bytes;
  c.dark_base_dn = std::floor(*std::min_element(dark.dark_dn.data.begin(), dark.dark_dn.data.end()));
  c.dark.resize(dark.dark_dn.data.size());
  c.gain.resize(k_hat.data.size());
  for (size_t i = 0; i < c.dark.size(); ++i) {
    const double code = std::nearbyint((dark.dark_dn.data[i] - c.dark_base_dn) / dark_step_dn);
    if (code >= 255) c.dark_exceptions.emplace_back(static_cast<uint32_t>(i), dark.dark_dn.data[i]);
    c.dark[i] = static_cast<uint8_t>(std::clamp(code, 0.0, 255.0));
    const double scale = gain_bytes == 1 ? 1024.0 : 262144.0, zero = gain_bytes == 1 ? 128.0 : 32768.0;
    const double max_code = gain_bytes == 1 ? 255.0 : 65535.0;
    const double g = std::nearbyint((k_hat.data[i] - 1.0) * scale + zero);
    c.gain_clipped += g < 0 || g > max_code;
    c.gain[i] = static_cast<uint16_t>(std::clamp(g, 0.0, max_code));
  }
  return c;
}

}  // namespace starsim::calib
