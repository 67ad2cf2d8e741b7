// Render-free synthetic centroid lists with attitude truth, for the star-id
// tests and bench (tests/calib/star_id_synthetic.h). A test may include sim/;
// calib/ may not.
//
// Each catalog star is projected through the TRUE camera at the true
// attitude; its detection and centroid noise follow the default scenario's
// measured detection table (docs/centroiding.md, "Detection on the default
// scenario": SNR >= 10 complete, 99.4 % at SNR 7-10, 68 % at 5-7, 10 % at
// 3-5) with SNR(V) = 10 · 10^(0.3 (6.2 − V)): 168 stars of SNR >= 10 in
// the Orion field of default_sky.yaml, as measured there, and SNR ≈ 64 at
// V = 3.5. The centroid σ per axis is 1.6 px / SNR (σ_PSF ≈ 1.15 px, ×√2 for
// the background), floor 0.01 px. The brightness the solver orders by is the
// flux with a magnitude error of mag_sigma (passband, colour). False stars
// fall uniformly on the detector with V uniform in [2, 7]. Stars closer than
// 2.5 px are one detection (docs/centroiding.md: "stars closer than ≈ 2.5 px
// (2σ) are one detection"): a flux-weighted centroid named after the brighter.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "calib/star_id.h"
#include "core/random.h"
#include "optics/camera.h"
#include "sim/catalog.h"

namespace starsim::calib::testing {

struct SynthListOptions {
  int false_stars = 0;
  double missing_fraction = 0;  // of the detected stars, dropped at random
  double mag_sigma = 0.1;       // magnitude error of the ordering brightness
  double snr_scale = 1.0;       // multiplies SNR(V) (exposure, aperture)
};

struct SynthList {
  std::vector<StarIdCentroid> centroids;
  std::vector<int64_t> truth_id;  // per centroid; -1 for a false star
};

inline std::vector<StarIdCatalogStar> StarIdCatalog(const sim::Catalog& catalog) {
  std::vector<StarIdCatalogStar> out;
  out.reserve(catalog.stars.size());
  for (const sim::Star& s : catalog.stars) out.push_back({s.id, s.u_icrs, s.v_mag});
  return out;
}

inline double SynthSnr(double v_mag, double snr_scale) { return snr_scale * 10 * std::pow(10.0, 0.3 * (6.2 - v_mag)); }

inline double DetectionProbability(double snr) {
  return snr >= 10 ? 1.0 : snr >= 7 ? 0.994 : snr >= 5 ? 0.68 : snr >= 3 ? 0.10 : 0.0;
}

inline Eigen::Matrix3d UniformRotation(DrawSequence& d) {
  Eigen::Quaterniond q(d.Normal(), d.Normal(), d.Normal(), d.Normal());
  return q.normalized().toRotationMatrix();
}

inline void Blend(SynthList* l) {
  auto& c = l->centroids;
  for (size_t i = 0; i < c.size(); ++i) {
    for (size_t j = i + 1; j < c.size(); ++j) {
      const double dx = c[i].x_px - c[j].x_px, dy = c[i].y_px - c[j].y_px;
      if (dx * dx + dy * dy > 2.5 * 2.5) continue;
      const double f = c[i].flux + c[j].flux, wi = c[i].flux / f;
      if (c[j].flux > c[i].flux) l->truth_id[i] = l->truth_id[j], c[i].cov_px2 = c[j].cov_px2;
      c[i].x_px = wi * c[i].x_px + (1 - wi) * c[j].x_px;
      c[i].y_px = wi * c[i].y_px + (1 - wi) * c[j].y_px;
      c[i].flux = f;
      c.erase(c.begin() + static_cast<long>(j));
      l->truth_id.erase(l->truth_id.begin() + static_cast<long>(j));
      --j;
    }
  }
}

inline SynthList MakeCentroidList(const std::vector<StarIdCatalogStar>& catalog, const optics::Camera& true_camera,
                                  const Eigen::Matrix3d& R_sensor_from_icrs, const SynthListOptions& o, DrawSequence& d) {
  SynthList out;
  const double cos_cone = std::cos(true_camera.BoundingConeHalfAngleRad(10));
  const Eigen::Vector3d b = R_sensor_from_icrs.row(2).transpose();
  auto add = [&](const Eigen::Vector2d& p, double v_mag, int64_t id) {
    const double snr = SynthSnr(v_mag, o.snr_scale);
    const double sigma = std::max(0.01, 1.6 / snr);
    StarIdCentroid c;
    c.x_px = p.x() + sigma * d.Normal();
    c.y_px = p.y() + sigma * d.Normal();
    c.cov_px2 = sigma * sigma * Eigen::Matrix2d::Identity();
    c.flux = std::pow(10.0, -0.4 * (v_mag + o.mag_sigma * d.Normal()));
    out.centroids.push_back(c);
    out.truth_id.push_back(id);
  };
  for (const StarIdCatalogStar& s : catalog) {
    if (s.u_icrs.dot(b) < cos_cone) continue;
    const auto p = true_camera.PixelFromSensorDirection(R_sensor_from_icrs * s.u_icrs);
    // Detection and missing draws are taken for every star in the cone so
    // that the sequence does not depend on earlier outcomes.
    const double u_det = d.Uniform(), u_miss = d.Uniform();
    if (!p || !true_camera.InsideDetector(*p, -5)) continue;
    if (u_det > DetectionProbability(SynthSnr(s.v_mag, o.snr_scale)) || u_miss < o.missing_fraction) continue;
    add(*p, s.v_mag, s.id);
  }
  Blend(&out);
  const auto& cp = true_camera.params();
  for (int i = 0; i < o.false_stars; ++i) {
    const Eigen::Vector2d p(5 + d.Uniform() * (cp.width_px - 10), 5 + d.Uniform() * (cp.height_px - 10));
    add(p, 2 + 5 * d.Uniform(), -1);
  }
  return out;
}

// Attitude error φ (A_est = exp([φ×]) A_true), radians, sensor frame.
inline Eigen::Vector3d ErrorRad(const Eigen::Matrix3d& est, const Eigen::Matrix3d& truth) {
  return AttitudeErrorRad(est, truth);
}

}  // namespace starsim::calib::testing
