#include "detector/detector_model.h"

#include <algorithm>
#include <cmath>

#include "core/parallel.h"
#include "core/random.h"

namespace starsim::detector {


Frame DetectorModel::Expose(const Image<float>& light_e, const ExposureRequest& r) const {
  const DetectorParams& p = params_;
  Frame frame;
  frame.dn = Image<uint16_t>(light_e.width, light_e.height);
  FrameMetadata& m = frame.meta;
  m.source = "synthetic";
  m.frame_index = static_cast<int64_t>(r.frame);
  m.exposure_s = r.exposure_s;
  m.gain_dn_per_e = p.gain_dn_per_e;
  m.black_level_dn = p.black_level_dn;
  m.temperature_c = p.temperature_c;
  m.adc_bits = p.adc_bits;
  m.bayer = p.bayer;
  m.sensor_width_px = r.sensor_width_px;
  m.sensor_height_px = r.sensor_height_px;
  m.origin_x_px = r.origin_x_px;
  m.origin_y_px = r.origin_y_px;

  const CounterRng shot(r.seed, Stream::kShotNoise);
  const CounterRng read(r.seed, Stream::kReadNoise);
  const double dark_e = DarkElectrons(r.exposure_s);
  const double max_dn = std::ldexp(1.0, p.adc_bits) - 1.0;
  const int width = light_e.width;

  ParallelFor(light_e.height, ResolveThreadCount(r.threads), [&](int64_t row_begin, int64_t row_end) {
    for (int64_t y = row_begin; y < row_end; ++y) {
      const uint64_t sensor_row = static_cast<uint64_t>(y + r.origin_y_px) * r.sensor_width_px;
      for (int x = 0; x < width; ++x) {
        const uint64_t pixel = sensor_row + static_cast<uint64_t>(x + r.origin_x_px);
        auto shot_draws = shot.At(r.trial, r.frame, pixel);
        auto read_draws = read.At(r.trial, r.frame, pixel);
        const double mean_e = static_cast<double>(light_e.at(x, static_cast<int>(y))) + dark_e;
        const double n_e = std::min<double>(static_cast<double>(shot_draws.Poisson(mean_e)), p.full_well_e);
        const double signal_e = n_e + p.read_noise_e * read_draws.Normal();
        const double dn = std::nearbyint(p.black_level_dn + p.gain_dn_per_e * signal_e);
        frame.dn.at(x, static_cast<int>(y)) = static_cast<uint16_t>(std::clamp(dn, 0.0, max_dn));
      }
    }
  });
  return frame;
}

}  // namespace starsim::detector
