#include "detector/frame_sources.h"

#include <cmath>

#include "core/errors.h"

namespace starsim::detector {

Image<float> FlatLightElectrons(const FlatIllumination& f, BayerPattern bayer, double exposure_s, int width,
                                int height, const ExposureRequest& r) {
  const int sensor_w = r.sensor_width_px > 0 ? r.sensor_width_px : width;
  const int sensor_h = r.sensor_height_px > 0 ? r.sensor_height_px : height;
  for (double g : f.channel_gain) {
    if (!std::isfinite(g) || g < 0) throw InputError("flat illumination", "channel_gain", "out of range", FormatValue(g), "[0, inf)");
  }
  if (!std::isfinite(f.rate_e_per_s) || f.rate_e_per_s < 0) {
    throw InputError("flat illumination", "rate_e_per_s", "out of range", FormatValue(f.rate_e_per_s), "[0, inf)");
  }
  for (const Ripple& w : f.ripples) {
    if (!(w.period_px > 0) || !std::isfinite(w.amplitude)) {
      throw InputError("flat illumination", "ripples", "period must be > 0 and amplitude finite", FormatValue(w.period_px), "(0, inf) px");
    }
  }
  const size_t n_ripples = f.ripples.size();
  std::vector<std::vector<double>> col_cos(n_ripples, std::vector<double>(width)), col_sin = col_cos;
  std::vector<double> row_cos(n_ripples), row_sin(n_ripples);
  for (size_t k = 0; k < n_ripples; ++k) {
    const double kx = 2 * M_PI * std::cos(f.ripples[k].angle_rad) / f.ripples[k].period_px;
    for (int x = 0; x < width; ++x) {
      col_cos[k][x] = std::cos(kx * (x + r.origin_x_px + 0.5));
      col_sin[k][x] = std::sin(kx * (x + r.origin_x_px + 0.5));
    }
  }
  Image<float> light(width, height);
  for (int y = 0; y < height; ++y) {
    const double v = (y + r.origin_y_px + 0.5) / sensor_h - 0.5;
    for (size_t k = 0; k < n_ripples; ++k) {
      const Ripple& w = f.ripples[k];
      const double phase = 2 * M_PI * std::sin(w.angle_rad) * (y + r.origin_y_px + 0.5) / w.period_px + w.phase_rad;
      row_cos[k] = std::cos(phase), row_sin[k] = std::sin(phase);
    }
    for (int x = 0; x < width; ++x) {
      const double u = (x + r.origin_x_px + 0.5) / sensor_w - 0.5;
      const int c = static_cast<int>(ChannelAt(bayer, x + r.origin_x_px, y + r.origin_y_px));
      double shape = 1.0 + f.gradient_x * u + f.gradient_y * v + f.curvature * (u * u + v * v);
      // cos(a + b) split into column and row factors: two cosines per row and column, not per pixel.
      for (size_t k = 0; k < f.ripples.size(); ++k) {
        shape += f.ripples[k].amplitude * (col_cos[k][x] * row_cos[k] - col_sin[k][x] * row_sin[k]);
      }
      light.at(x, y) = static_cast<float>(std::max(0.0, f.rate_e_per_s * f.channel_gain[c] * shape * exposure_s));
    }
  }
  return light;
}

Frame ExposeFlat(const DetectorModel& detector, const FlatIllumination& illumination, int width, int height,
                 const ExposureRequest& request) {
  const Image<float> light =
      FlatLightElectrons(illumination, detector.params().bayer, request.exposure_s, width, height, request);
  Frame frame = detector.Expose(light, request);
  frame.meta.extra["image_type"] = "flat";
  return frame;
}

}  // namespace starsim::detector
