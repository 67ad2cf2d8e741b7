#include "sim/lens_rig.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/random.h"

namespace starsim::sim {
namespace {

// The rig's joint noise: its own counter (trial) on the scenario-sampling stream.
constexpr uint64_t kJointNoiseTrial = 0x1e45;

void Check(bool ok, const std::string& source, const std::string& key, double v, const std::string& accepted) {
  if (!ok) throw InputError(source, key, "out of range", FormatValue(v), accepted);
}

// Where the chief ray of a beam direction d (sensor frame) lands: the truth
// geometry (calib/lens_calibration.h documents the same model).
struct Landing {
  bool ok = false;
  double x_px = 0, y_px = 0, h = 0, azimuth_rad = 0, w020_m = 0;
};

Landing Land(const LensRigConfig& c, const Eigen::Vector3d& d) {
  Landing l;
  if (d.z() <= 0) return l;
  const double f = c.focal_length_m;
  const Eigen::Vector2d ideal = f * d.head<2>() / d.z();
  const double corner_m = 0.5 * std::hypot(c.width_px, c.height_px) * c.pitch_m;
  l.h = ideal.norm() / corner_m;
  const double shift_m = 2.0 * c.f_number * c.lens.w.w311_m * l.h * l.h * l.h;  // W311: ε = 2 F# ∇W
  const Eigen::Vector2d image = ideal.norm() > 0 ? Eigen::Vector2d(ideal + shift_m * ideal.normalized()) : ideal;
  const Eigen::Matrix3d detector_to_sensor = (Eigen::AngleAxisd(c.truth.psi_rad, Eigen::Vector3d::UnitZ()) *
                                              Eigen::AngleAxisd(c.truth.theta_rad, Eigen::Vector3d::UnitY()) *
                                              Eigen::AngleAxisd(c.truth.phi_rad, Eigen::Vector3d::UnitX()))
                                                 .toRotationMatrix();
  const Eigen::Vector3d origin(c.truth.ix_m, c.truth.iy_m, f + c.truth.iz_m);  // detector reference point
  const Eigen::Vector3d normal = detector_to_sensor.col(2);
  const Eigen::Vector3d ray(image.x(), image.y(), f);
  const double t = normal.dot(origin) / normal.dot(ray);
  const Eigen::Vector3d on_plane = t * ray - origin;
  l.x_px = 0.5 * c.width_px + detector_to_sensor.col(0).dot(on_plane) / c.pitch_m;
  l.y_px = 0.5 * c.height_px + detector_to_sensor.col(1).dot(on_plane) / c.pitch_m;
  l.azimuth_rad = std::atan2(ideal.y(), ideal.x()) - c.truth.psi_rad;
  // Detector beyond focus by (t − 1) f along the axis; a near source focuses f²/(D − f) behind.
  const double behind_m = std::isfinite(c.source_distance_m) ? f * f / (c.source_distance_m - f) : 0.0;
  l.w020_m = (behind_m - (t - 1.0) * f) / (8.0 * c.f_number * c.f_number);
  l.ok = true;
  return l;
}

}  // namespace

void ValidateLensRigConfig(const LensRigConfig& c, const std::string& s) {
  Check(c.width_px >= 64 && c.width_px <= 20000, s, "camera.width_px", c.width_px, "[64, 20000]");
  Check(c.height_px >= 64 && c.height_px <= 20000, s, "camera.height_px", c.height_px, "[64, 20000]");
  Check(c.pitch_m > 0.5e-6 && c.pitch_m < 50e-6, s, "camera.pitch_um", c.pitch_m * 1e6, "(0.5, 50)");
  Check(c.f_number >= 1.0 && c.f_number <= 22, s, "camera.f_number", c.f_number, "[1, 22]");
  Check(c.source_distance_m > 10 * c.focal_length_m, s, "source.distance_m", c.source_distance_m, "> 10 focal lengths, or inf");
  Check(c.rings >= 1 && c.rings <= 1000, s, "scan.rings", c.rings, "[1, 1000]");
  Check(c.rolls >= 1 && c.rolls <= 3600, s, "scan.rolls", c.rolls, "[1, 3600]");
  Check(c.off_axis_max_deg >= c.off_axis_min_deg, s, "scan.off_axis_max_deg", c.off_axis_max_deg, ">= scan.off_axis_min_deg");
  Check(c.window_px >= 16 && c.window_px <= 256, s, "rig.window_px", c.window_px, "[16, 256]");
  Check(c.samples_per_pixel >= 2 && c.samples_per_pixel <= 16, s, "rig.samples_per_pixel", c.samples_per_pixel, "[2, 16]");
  Check(c.grid_n >= 32 && c.grid_n <= 1024 && c.grid_n % 2 == 0, s, "rig.grid_n", c.grid_n, "even, [32, 1024]");
  Check(c.wavelengths_per_channel >= 1 && c.wavelengths_per_channel <= 16, s, "source.wavelengths_per_channel",
        c.wavelengths_per_channel, "[1, 16]");
  // Q = λ F# / dx ≥ 2 at 400 nm keeps the intensity sampled (optics/seidel.h).
  const double q = 400e-9 * c.f_number / (c.pitch_m / c.samples_per_pixel);
  Check(q >= 2.0, s, "rig.samples_per_pixel", c.samples_per_pixel, "with Q = 400 nm F# / (pitch / s) >= 2");
  detector::ValidateDetectorParams(c.detector, s);
}

LensRig::LensRig(const LensRigConfig& config)
    : config_(config), detector_(config.detector), lamp_(BlackbodyPhotonShape(config.lamp_temperature_k)) {
  // Equal-electron bins of lamp × QE per channel; weights per green electron.
  const auto& qe = config_.detector.qe;
  std::array<double, 3> total{};
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < WavelengthGrid::kCount; ++i) total[c] += lamp_[i] * qe.channel[c][i];
  }
  const int k_nodes = config_.wavelengths_per_channel;
  for (int c = 0; c < 3; ++c) {
    double acc = 0, sum_e = 0, sum_el = 0;
    int bin = 0;
    for (int i = 0; i < WavelengthGrid::kCount && bin < k_nodes; ++i) {
      const double e = lamp_[i] * qe.channel[c][i];
      acc += e, sum_e += e, sum_el += e * WavelengthGrid::WavelengthNm(i);
      if (acc >= total[c] * (bin + 1) / k_nodes || i == WavelengthGrid::kCount - 1) {
        wavelength_m_[c].push_back(sum_e > 0 ? 1e-9 * sum_el / sum_e : 550e-9);
        weight_[c].push_back(sum_e / total[1]);
        sum_e = sum_el = 0;
        ++bin;
      }
    }
  }
}

LensRigJoints LensRig::Commanded(int index) const {
  const int ring = index / config_.rolls, roll = index % config_.rolls;
  const double span = config_.off_axis_max_deg - config_.off_axis_min_deg;
  const double off_deg = config_.off_axis_min_deg + (config_.rings > 1 ? span * ring / (config_.rings - 1) : 0.0);
  return {2.0 * M_PI * roll / config_.rolls, off_deg * M_PI / 180.0, 0.0};
}

LensRigImage LensRig::Render(int index) const {
  const LensRigConfig& c = config_;
  LensRigImage img;
  char name[32];
  std::snprintf(name, sizeof name, "lens_%04d", index);
  img.name = name;
  img.commanded = Commanded(index);
  DrawSequence noise = CounterRng(c.seed, Stream::kScenarioSampling).At(kJointNoiseTrial, static_cast<uint64_t>(index), 0);
  img.actual = img.commanded;
  img.actual.roll_rad += c.platform_noise_rad * noise.Normal();
  img.actual.pitch_rad += c.platform_noise_rad * noise.Normal();
  img.actual.yaw_rad += c.platform_noise_rad * noise.Normal();
  // Beam in the platform-zero frame, then into the sensor frame through the joints.
  const Eigen::Vector3d beam =
      Eigen::Vector3d(c.truth.lx_m / c.collimator_focal_length_m, c.truth.ly_m / c.collimator_focal_length_m, 1.0).normalized();
  const Eigen::Matrix3d platform = (Eigen::AngleAxisd(img.actual.pitch_rad, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(img.actual.yaw_rad, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(img.actual.roll_rad, Eigen::Vector3d::UnitZ()))
                                       .toRotationMatrix();
  const Landing land = Land(c, platform.transpose() * beam);
  img.chief_x_px = land.x_px, img.chief_y_px = land.y_px;
  img.h = land.h, img.azimuth_rad = land.azimuth_rad, img.w020_m = land.w020_m;
  const int half = c.window_px / 2;
  img.on_sensor = land.ok && land.x_px >= 0 && land.x_px < c.width_px && land.y_px >= 0 && land.y_px < c.height_px;
  const int cx = land.ok ? static_cast<int>(std::floor(std::clamp(land.x_px, -1e6, 1e6))) : c.width_px / 2;
  const int cy = land.ok ? static_cast<int>(std::floor(std::clamp(land.y_px, -1e6, 1e6))) : c.height_px / 2;
  const int x0 = std::clamp(cx - half, 0, c.width_px - c.window_px), y0 = std::clamp(cy - half, 0, c.height_px - c.window_px);
  Image<float> light(c.window_px, c.window_px, 0.0f);
  if (land.ok) {
    optics::SeidelLens lens = c.lens;
    lens.w.w020_m = land.w020_m;
    const int n = c.grid_n, s = c.samples_per_pixel;
    double cen_sum = 0, cen_x = 0, cen_y = 0;
    for (int ch = 0; ch < 3; ++ch) {
      for (size_t k = 0; k < wavelength_m_[ch].size(); ++k) {
        const optics::PsfGrid g = optics::MonochromaticPsf(lens, c.f_number, land.h, land.azimuth_rad, wavelength_m_[ch][k],
                                                           n, c.pitch_m / s, false);
        const double w = c.source_green_e * weight_[ch][k];
        for (int j = 0; j < n; ++j) {
          // Sample (i, j) is a square of side 1/s px centred (i − n/2)/s px from the chief ray.
          const double top = land.y_px + (j - n / 2 - 0.5) / s;
          const int py = static_cast<int>(std::floor(top));
          const double fy = std::min(1.0, (py + 1 - top) * s);
          for (int i = 0; i < n; ++i) {
            const double v = w * g.value[static_cast<size_t>(j) * n + i];
            if (ch == 1) {
              cen_sum += v, cen_x += v * (i - n / 2) / s, cen_y += v * (j - n / 2) / s;
            }
            const double left = land.x_px + (i - n / 2 - 0.5) / s;
            const int px = static_cast<int>(std::floor(left));
            const double fx = std::min(1.0, (px + 1 - left) * s);
            for (int by = 0; by < 2; ++by) {
              const int yy = py + by - y0;
              const double wy = by ? 1 - fy : fy;
              if (wy <= 0 || yy < 0 || yy >= c.window_px) continue;
              for (int bx = 0; bx < 2; ++bx) {
                const int xx = px + bx - x0;
                const double wx = bx ? 1 - fx : fx;
                if (wx <= 0 || xx < 0 || xx >= c.window_px) continue;
                if (static_cast<int>(detector::ChannelAt(c.detector.bayer, xx + x0, yy + y0)) != ch &&
                    c.detector.bayer != detector::BayerPattern::kMono) continue;
                light.at(xx, yy) += static_cast<float>(v * wx * wy);
              }
            }
          }
        }
      }
    }
    img.centroid_x_px = land.x_px + (cen_sum > 0 ? cen_x / cen_sum : 0);
    img.centroid_y_px = land.y_px + (cen_sum > 0 ? cen_y / cen_sum : 0);
  }
  detector::ExposureRequest req;
  req.exposure_s = c.exposure_s;
  req.seed = c.seed;
  req.frame = static_cast<uint64_t>(index);
  req.sensor_width_px = c.width_px, req.sensor_height_px = c.height_px;
  req.origin_x_px = x0, req.origin_y_px = y0;
  req.threads = 1;
  img.frame = detector_.Expose(light, req);
  img.frame.meta.pitch_x_m = img.frame.meta.pitch_y_m = c.pitch_m;
  img.frame.meta.camera_model = "lens survey rig (sim/lens_rig.h)";
  img.frame.meta.extra["survey_image"] = img.name;
  return img;
}

std::vector<LensRigImage> LensRig::RenderAll(const std::function<void(int, int)>& progress) const {
  const int n = ImageCount();
  std::vector<LensRigImage> out(n);
  std::atomic<int> done{0};
  ParallelFor(n, config_.threads, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      out[i] = Render(static_cast<int>(i));
      const int d = ++done;
      if (progress && (d % 50 == 0 || d == n)) progress(d, n);
    }
  });
  return out;
}

}  // namespace starsim::sim
