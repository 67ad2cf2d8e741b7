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
  Image<float> light(width, height);
  for (int y = 0; y < height; ++y) {
    const double v = (y + r.origin_y_px + 0.5) / sensor_h - 0.5;
    for (int x = 0; x < width; ++x) {
      const double u = (x + r.origin_x_px + 0.5) / sensor_w - 0.5;
      const int c = static_cast<int>(ChannelAt(bayer, x + r.origin_x_px, y + r.origin_y_px));
      const double shape = 1.0 + f.gradient_x * u + f.gradient_y * v + f.curvature * (u * u + v * v);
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
