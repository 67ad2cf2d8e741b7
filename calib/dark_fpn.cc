#include "calib/dark_fpn.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"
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

double DarkReference::DarkAt(int x, int y, double frame_ob_mean_dn) const {
  const double shift = std::isfinite(frame_ob_mean_dn) && std::isfinite(ob_mean_dn) ? frame_ob_mean_dn - ob_mean_dn : 0.0;
  return dark_dn.at(x, y) + shift;
}

DarkReferenceBuilder::DarkReferenceBuilder(DarkReferenceOptions options) : options_(options) {}

void DarkReferenceBuilder::Add(const Frame& dark) {
  if (frames_ == 0) {
    width_ = dark.width(), height_ = dark.height();
    exposure_s_ = dark.meta.exposure_s, temperature_c_ = dark.meta.temperature_c;
    sum_.assign(static_cast<size_t>(width_) * height_, 0.0);
    sum2_.assign(sum_.size(), 0.0);
  }
  CheckSameGeometry(dark, width_, height_, "dark frames");
  if (std::fabs(dark.meta.exposure_s - exposure_s_) > 1e-9 * std::max(1.0, exposure_s_)) {
    throw InputError("detector calibration", "dark frames", "darks of one reference differ in exposure time",
                     FormatValue(dark.meta.exposure_s), FormatValue(exposure_s_) + " s");
  }
  for (size_t i = 0; i < sum_.size(); ++i) {
    const double v = dark.dn.data[i];
    sum_[i] += v, sum2_[i] += v * v;
  }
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

Image<double> SameColourBoxMean(const Image<double>& v, const detector::FrameMetadata& g, int window_px) {
  const int w = v.width, h = v.height, half = window_px / 2;
  // Integral images of value and count per colour, (w+1) × (h+1).
  std::vector<std::vector<double>> sum(detector::kNumChannels, std::vector<double>(static_cast<size_t>(w + 1) * (h + 1), 0.0));
  std::vector<std::vector<int>> count(detector::kNumChannels, std::vector<int>(sum[0].size(), 0));
  auto at = [w](int x, int y) { return static_cast<size_t>(y) * (w + 1) + x; };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int c = static_cast<int>(detector::ChannelAt(g.bayer, x + g.origin_x_px, y + g.origin_y_px));
      for (int k = 0; k < detector::kNumChannels; ++k) {
        const double val = k == c ? v.at(x, y) : 0.0;
        sum[k][at(x + 1, y + 1)] = val + sum[k][at(x, y + 1)] + sum[k][at(x + 1, y)] - sum[k][at(x, y)];
        count[k][at(x + 1, y + 1)] = (k == c) + count[k][at(x, y + 1)] + count[k][at(x + 1, y)] - count[k][at(x, y)];
      }
    }
  }
  Image<double> out(w, h);
  for (int y = 0; y < h; ++y) {
    const int y0 = std::max(0, y - half), y1 = std::min(h, y + half + 1);
    for (int x = 0; x < w; ++x) {
      const int x0 = std::max(0, x - half), x1 = std::min(w, x + half + 1);
      const int c = static_cast<int>(detector::ChannelAt(g.bayer, x + g.origin_x_px, y + g.origin_y_px));
      const double s = sum[c][at(x1, y1)] - sum[c][at(x0, y1)] - sum[c][at(x1, y0)] + sum[c][at(x0, y0)];
      const int n = count[c][at(x1, y1)] - count[c][at(x0, y1)] - count[c][at(x1, y0)] + count[c][at(x0, y0)];
      out.at(x, y) = s / n;
    }
  }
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
  Image<double> e(w, h, 0.0);
  for (const Frame& f : frames) {
    CheckSameGeometry(f, w, h, "flat frames");
    const double ob = OpticalBlackMeanDn(f);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) e.at(x, y) += (f.dn.at(x, y) - dark_.DarkAt(x, y, ob)) / frames.size();  // eq. 3.5
    }
  }
  if (slopes_.empty()) geometry_ = frames.front().meta;
  const Image<double> e_tilde = SameColourBoxMean(e, geometry_, options_.window_px);  // eq. 3.8
  std::vector<float> m(e.data.size());
  for (size_t i = 0; i < m.size(); ++i) m[i] = static_cast<float>(e_tilde.data[i] > 0 ? e.data[i] / e_tilde.data[i] : 1.0);  // eq. 3.10
  slopes_.push_back(std::move(m));
}

Image<float> FpnEstimator::Finish(std::vector<uint16_t>* kept_per_pixel) const {
  const size_t n1 = slopes_.size();
  if (n1 < 2) {
    throw InputError("detector calibration", "flat configurations", "too few card positions", std::to_string(n1),
                     ">= 2 (the thesis used 56)");
  }
  const int w = dark_.dark_dn.width, h = dark_.dark_dn.height;
  const size_t n = static_cast<size_t>(w) * h;
  std::vector<double> mean(n, 0.0), sd(n, 0.0);
  for (const auto& m : slopes_) for (size_t i = 0; i < n; ++i) mean[i] += m[i] / static_cast<double>(n1);  // eq. 3.9
  double sigma_bar = 0;
  for (size_t i = 0; i < n; ++i) {
    double v = 0;
    for (const auto& m : slopes_) v += (m[i] - mean[i]) * (m[i] - mean[i]);
    sd[i] = std::sqrt(v / static_cast<double>(n1 - 1));  // eq. 3.11
    sigma_bar += sd[i] / static_cast<double>(n);
  }
  Image<float> k_hat(w, h);
  if (kept_per_pixel) kept_per_pixel->assign(n, 0);
  const double limit = options_.outlier_p * sigma_bar;
  for (size_t i = 0; i < n; ++i) {
    double s = 0;
    int kept = 0;
    for (const auto& m : slopes_) {
      if (std::fabs(m[i] - mean[i]) <= limit) s += m[i], ++kept;  // eq. 3.12
    }
    k_hat.data[i] = static_cast<float>(kept > 0 ? s / kept : mean[i]);  // eq. 3.13
    if (kept_per_pixel) (*kept_per_pixel)[i] = static_cast<uint16_t>(kept);
  }
  return k_hat;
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
    const double m = sum[c] / n[c];
    out.push_back({std::string(detector::ChannelName(static_cast<detector::Channel>(c))), m,
                   std::sqrt(std::max(0.0, (sum2[c] - n[c] * m * m) / (n[c] - 1)))});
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
