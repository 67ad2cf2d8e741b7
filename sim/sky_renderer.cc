#include "sim/sky_renderer.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/spectrum.h"
#include "core/units.h"

namespace starsim::sim {
SkyRenderer::SkyRenderer(const Catalog& catalog, const StarIndex& index, const optics::Camera& camera,
                         const optics::Psf& psf, const detector::DetectorModel& detector)
    : catalog_(catalog), index_(index), camera_(camera), psf_(psf), detector_(detector) {
  for (const Star& s : catalog_.stars) {
    max_pm_rad_per_yr_ = std::max(max_pm_rad_per_yr_, std::hypot(s.pm_ra_cosdec_rad_per_yr, s.pm_dec_rad_per_yr));
    max_parallax_rad_ = std::max(max_parallax_rad_, s.parallax_rad);
  }
}

std::array<double, 3> SkyRenderer::RatePerS(int i) const {
  if (rate_table_) return (*rate_table_)[static_cast<size_t>(i)];
  const Star& star = catalog_.stars[i];
  return ElectronRatePerChannel(StarPhotonIrradiance(star.v_mag, star.b_v), detector_.params().qe,
                                        camera_.pupil_area_m2(), camera_.params().optics_transmission);
}

std::vector<std::array<double, 3>> SkyRenderer::ElectronRateTable(int threads) const {
  std::vector<std::array<double, 3>> table(catalog_.stars.size());
  ParallelFor(static_cast<int64_t>(table.size()), threads, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) table[static_cast<size_t>(i)] = RatePerS(static_cast<int>(i));
  });
  return table;
}

std::vector<StarTruth> SkyRenderer::ProjectStars(const SkyScene& scene, double margin_px) const {
  const Eigen::Matrix3d& R = scene.attitude.R_sensor_from_icrs();
  const Eigen::Vector3d boresight = scene.attitude.boresight_icrs();
  const std::optional<ApparentPlace>& apparent = scene.apparent_place;
  if (apparent) STARSIM_CHECK_EQ(apparent->catalog_epoch_jyear(), catalog_.astrometry_epoch_jyear);
  // The index holds catalog places; apparent places lie within MaxShiftRad of them.
  const double cone_rad = camera_.BoundingConeHalfAngleRad(margin_px) + 1e-3 +
                          (apparent ? apparent->MaxShiftRad(max_pm_rad_per_yr_, max_parallax_rad_) : 0.0);
  std::vector<StarTruth> out;
  for (int i : index_.QueryCone(boresight, cone_rad, scene.render_mag_limit)) {
    const Star& star = catalog_.stars[i];
    const Eigen::Vector3d u = apparent ? apparent->Apparent(star) : star.u_icrs;
    const auto p = camera_.PixelFromSensorDirection(R * u);
    if (!p || !camera_.InsideDetector(*p, margin_px)) continue;
    StarTruth t;
    t.star_index = i;
    t.u_drawn = u;
    t.b_v = star.b_v;
    t.x_px = p->x();
    t.y_px = p->y();
    const Eigen::Vector3d d = R * u;
    t.ideal_x_px = camera_.principal_point_px().x() + camera_.focal_length_px() * d.x() / d.z();
    t.ideal_y_px = camera_.principal_point_px().y() + camera_.focal_length_px() * d.y() / d.z();
    t.centroid_x_px = t.centroid_y_px = std::numeric_limits<double>::quiet_NaN();
    if (scene.star_flux_scale) t.flux_scale = scene.star_flux_scale(i);
    const auto rate = RatePerS(i);
    for (int c = 0; c < 3; ++c) t.expected_e[c] = rate[c] * scene.exposure_s * t.flux_scale;
    out.push_back(t);
  }
  std::stable_sort(out.begin(), out.end(), [&](const StarTruth& a, const StarTruth& b) {
    return catalog_.stars[a.star_index].v_mag < catalog_.stars[b.star_index].v_mag;
  });
  return out;
}

namespace {

// The whole frame's time span: the last row ends (H − 1)·line_time after the first.
double FrameSpanS(const SkyScene& scene, int sensor_h) {
  return scene.exposure_s + (sensor_h - 1) * scene.line_time_s;
}

Eigen::Matrix3d RotationAt(const SkyScene& scene, double t_s) {
  const Eigen::Vector3d& w = scene.rate_sensor_rad_per_s;
  const double angle = w.norm() * (t_s - 0.5 * scene.exposure_s);
  if (angle == 0.0) return scene.attitude.R_sensor_from_icrs();
  return Eigen::AngleAxisd(angle, w.normalized()).toRotationMatrix() * scene.attitude.R_sensor_from_icrs();
}

}  // namespace

std::vector<SkyRenderer::Candidate> SkyRenderer::Candidates(const SkyScene& scene) const {
  const int sensor_h = camera_.params().height_px;
  const double support_px = psf_.SupportRadiusPx() + 1.0;
  const double span_s = FrameSpanS(scene, sensor_h);
  const bool moving = scene.rate_sensor_rad_per_s.norm() > 0.0;
  // A bound on the smear (small angles; 1.5× for the projection's off-axis stretch).
  const double motion_px = moving ? 1.5 * scene.rate_sensor_rad_per_s.norm() * span_s * camera_.focal_length_px() + 1.0 : 0.0;
  std::vector<StarTruth> truths = ProjectStars(scene, support_px + motion_px);
  const double pupil_m2 = camera_.pupil_area_m2();
  const Eigen::Matrix3d& R = scene.attitude.R_sensor_from_icrs();
  for (size_t k = 0; k < scene.extra_sources.size(); ++k) {
    const ExtraSource& src = scene.extra_sources[k];
    const auto p = camera_.PixelFromSensorDirection(R * src.u_icrs);
    if (!p || !camera_.InsideDetector(*p, support_px + motion_px)) continue;
    StarTruth t;
    t.star_index = -1 - static_cast<int>(k);
    t.u_drawn = src.u_icrs;
    t.b_v = src.b_v;
    t.x_px = t.ideal_x_px = p->x();
    t.y_px = t.ideal_y_px = p->y();
    t.centroid_x_px = t.centroid_y_px = std::numeric_limits<double>::quiet_NaN();
    const auto rate = ElectronRatePerChannel(StarPhotonIrradiance(src.v_mag, src.b_v),
                                                     detector_.params().qe, pupil_m2, camera_.params().optics_transmission);
    for (int c = 0; c < 3; ++c) t.expected_e[c] = rate[c] * scene.exposure_s;
    truths.push_back(t);
  }
  std::vector<Candidate> out;
  out.reserve(truths.size());
  for (const StarTruth& t : truths) {
    Candidate c{t, {}, 0, 0, 0, 0};
    if (!moving) {
      c.path.push_back({t.x_px, t.y_px, 0.0, span_s});
    } else {
      const Eigen::Vector3d& u = t.u_drawn;
      const auto a = camera_.PixelFromSensorDirection(RotationAt(scene, 0.0) * u);
      const auto b = camera_.PixelFromSensorDirection(RotationAt(scene, span_s) * u);
      const double length_px = a && b ? (*b - *a).norm() : motion_px;
      const int steps = std::max(1, static_cast<int>(std::ceil(length_px / 0.25)));
      for (int k = 0; k < steps; ++k) {
        const double t0 = span_s * k / steps, t1 = span_s * (k + 1) / steps;
        const auto p = camera_.PixelFromSensorDirection(RotationAt(scene, 0.5 * (t0 + t1)) * u);
        if (p) c.path.push_back({p->x(), p->y(), t0, t1});
      }
      if (c.path.empty()) continue;
    }
    c.x_lo = c.x_hi = c.path[0].x_px;
    c.y_lo = c.y_hi = c.path[0].y_px;
    for (const PathStep& s : c.path) {
      c.x_lo = std::min(c.x_lo, s.x_px), c.x_hi = std::max(c.x_hi, s.x_px);
      c.y_lo = std::min(c.y_lo, s.y_px), c.y_hi = std::max(c.y_hi, s.y_px);
    }
    c.x_lo -= support_px, c.x_hi += support_px, c.y_lo -= support_px, c.y_hi += support_px;
    out.push_back(std::move(c));
  }
  return out;
}

// One stamp row's share of a star's truth sums: its electrons, their x and
// y moments, and (green rows on the sensor) the fraction on the detector.
// Four partial sums in a fixed order: fast, and the same bits every run.
void SkyRenderer::AddRowSums(const double* row, int x0, int width, int y, double e_c, double weight, bool count_enclosed,
                             int sensor_w, StampSums* sums) {
  double s0[4] = {0, 0, 0, 0}, s1[4] = {0, 0, 0, 0};
  int i = 0;
  for (; i + 4 <= width; i += 4) {
    for (int k = 0; k < 4; ++k) s0[k] += row[i + k], s1[k] += row[i + k] * (i + k);
  }
  for (; i < width; ++i) s0[0] += row[i], s1[0] += row[i] * i;
  const double sum = (s0[0] + s0[1]) + (s0[2] + s0[3]), moment = (s1[0] + s1[1]) + (s1[2] + s1[3]);
  sums->light_e += e_c * sum;
  sums->light_x += e_c * (moment + (x0 + 0.5) * sum);
  sums->light_y += e_c * sum * (y + 0.5);
  if (!count_enclosed) return;
  if (x0 >= 0 && x0 + width <= sensor_w) {
    sums->enclosed_g += sum * weight;
  } else {
    double inside = 0;
    for (int k = std::max(0, -x0); k < std::min(width, sensor_w - x0); ++k) inside += row[k];
    sums->enclosed_g += inside * weight;
  }
}

void SkyRenderer::RenderStamps(const SkyScene& scene, const Candidate& cand, const Window& win, int row0,
                               int row1, StampSums* sums, Image<float>* image) const {
  const StarTruth& t = cand.truth;
  const int sensor_w = camera_.params().width_px, sensor_h = camera_.params().height_px;
  const detector::BayerPattern bayer = detector_.params().bayer;
  const bool moving = cand.path.size() > 1 || scene.rate_sensor_rad_per_s.norm() > 0.0;
  // The mosaic's colour by pixel parity (ChannelAt once per 2×2 cell).
  int colour[2][2];
  for (int py = 0; py < 2; ++py) for (int px = 0; px < 2; ++px) colour[py][px] = static_cast<int>(detector::ChannelAt(bayer, px, py));
  for (const PathStep& step : cand.path) {
    for (int c = 0; c < 3; ++c) {
      // Skip channels with no light; mono sensors use the green channel only.
      if (t.expected_e[c] <= 0.0) continue;
      if (bayer == detector::BayerPattern::kMono && c != 1) continue;
      const optics::PsfStamp stamp = psf_.RenderStar(step.x_px, step.y_px, c, t.b_v);
      for (int j = 0; j < stamp.height; ++j) {
        const int y = stamp.y0 + j;
        // With motion, row y collects this step's light only inside its own
        // exposure [y·line_time, y·line_time + T]: the overlap, as a fraction of T.
        double weight = 1.0;
        if (moving) {
          const double open = y * scene.line_time_s;
          const double overlap = std::min(step.t1_s, open + scene.exposure_s) - std::max(step.t0_s, open);
          if (overlap <= 0.0) continue;
          weight = overlap / scene.exposure_s;
        }
        const double e_c = t.expected_e[c] * weight;
        const double* row = stamp.fraction.data() + static_cast<size_t>(j) * stamp.width;
        if (sums) AddRowSums(row, stamp.x0, stamp.width, y, e_c, weight, c == 1 && y >= 0 && y < sensor_h, sensor_w, sums);
        if (y < row0 || y >= row1) continue;
        // The window's columns of this channel's pixels: every other one (all on a mono sensor).
        const int i_lo = std::max(0, win.x0_px - stamp.x0), i_hi = std::min(stamp.width, win.x0_px + win.width_px - stamp.x0);
        for (int parity = 0; parity < 2; ++parity) {
          if (colour[y & 1][parity] != c) continue;
          const int first = i_lo + (((stamp.x0 + i_lo) & 1) != parity ? 1 : 0);
          float* out = &image->at(0, y - win.y0_px);
          const int shift = stamp.x0 - win.x0_px;  // out[shift + i] is stamp column i; >= 0 for i >= i_lo
          for (int i = first; i < i_hi; i += 2) out[shift + i] += static_cast<float>(row[i] * e_c);
        }
      }
    }
  }
}

std::array<double, 3> SkyRenderer::SkyElectronsPerPixel(const SkyScene& scene) const {
  // A V = μ source per arcsec², times the pixel's solid angle.
  std::array<double, 3> out{};
  if (!std::isfinite(scene.sky_background_vmag_per_arcsec2)) return out;
  const double pixel_arcsec2 = std::pow(camera_.params().pitch_m / camera_.params().focal_length_m * kArcsecPerRad, 2);
  const double vmag_per_px = scene.sky_background_vmag_per_arcsec2 - 2.5 * std::log10(pixel_arcsec2);
  const auto rate = ElectronRatePerChannel(StarPhotonIrradiance(vmag_per_px, kSolarBv), detector_.params().qe,
                                                   camera_.pupil_area_m2(), camera_.params().optics_transmission);
  for (int c = 0; c < 3; ++c) out[c] = rate[c] * scene.exposure_s;
  return out;
}

SkyFrame SkyRenderer::Render(const SkyScene& scene, const RenderRequest& request) const {
  const int sensor_w = camera_.params().width_px, sensor_h = camera_.params().height_px;
  Window win = request.window;
  if (win.width_px == 0 || win.height_px == 0) win = {0, 0, sensor_w, sensor_h};
  return RenderWindow(scene, request, win, Candidates(scene), SkyElectronsPerPixel(scene));
}

std::vector<SkyFrame> SkyRenderer::RenderWindows(const SkyScene& scene, const RenderRequest& request,
                                                 const std::vector<Window>& windows) const {
  const std::vector<Candidate> candidates = Candidates(scene);
  const std::array<double, 3> sky = SkyElectronsPerPixel(scene);
  std::vector<SkyFrame> out;
  out.reserve(windows.size());
  for (const Window& w : windows) out.push_back(RenderWindow(scene, request, w, candidates, sky));
  return out;
}

SkyFrame SkyRenderer::RenderWindow(const SkyScene& scene, const RenderRequest& request, const Window& win,
                                   const std::vector<Candidate>& all, const std::array<double, 3>& sky_e_per_px) const {
  const int sensor_w = camera_.params().width_px, sensor_h = camera_.params().height_px;
  STARSIM_CHECK(win.x0_px >= 0 && win.y0_px >= 0 && win.width_px > 0 && win.height_px > 0 &&
                win.x0_px + win.width_px <= sensor_w && win.y0_px + win.height_px <= sensor_h);
  const detector::BayerPattern bayer = detector_.params().bayer;

  SkyFrame out;
  out.expected_star_e = Image<float>(win.width_px, win.height_px, 0.0f);
  // Stamp mode: a window renders only the stars whose stamps reach it, in
  // the candidates' order, so its pixels sum the same terms as the whole
  // frame's. Those whose centres are on it are listed in the truth.
  std::vector<const Candidate*> candidates;
  for (const Candidate& c : all) {
    if (c.x_hi < win.x0_px || c.x_lo > win.x0_px + win.width_px || c.y_hi < win.y0_px ||
        c.y_lo > win.y0_px + win.height_px)
      continue;
    candidates.push_back(&c);
  }
  // Stamps in parallel, bit-identical on any thread count: the window's rows
  // are cut into one band per thread; each band adds, in catalog order, the
  // rows of every stamp that reach it (a stamp crossing a band edge is
  // rendered by both bands), so every pixel sums the same terms in the same
  // order as one thread would. A star's truth sums over its whole stamp are
  // taken by the band holding its centre row.
  std::vector<StampSums> sums(candidates.size());
  const int bands = std::max(1, std::min(ResolveThreadCount(request.threads), win.height_px));
  // Band edges that share the stamp rows equally (the sky is uneven); any
  // edges give the same bits, these only balance the threads.
  std::vector<double> load(win.height_px + 1, 0.0);
  for (const Candidate* c : candidates) {
    const int r0 = std::clamp(static_cast<int>(std::floor(c->y_lo)) - win.y0_px, 0, win.height_px);
    const int r1 = std::clamp(static_cast<int>(std::ceil(c->y_hi)) - win.y0_px, 0, win.height_px);
    load[r0] += 1.0, load[r1] -= 1.0;
  }
  std::vector<int> edge(bands + 1, win.y0_px + win.height_px);
  edge[0] = win.y0_px;
  double total = 0, running = 0;
  for (int y = 0; y < win.height_px; ++y) running += load[y], load[y] = running + 1e-3, total += load[y];
  double cumulative = 0;
  for (int y = 0, band = 1; y < win.height_px && band < bands; ++y) {
    cumulative += load[y];
    if (cumulative >= total * band / bands) edge[band++] = win.y0_px + y + 1;
  }
  ParallelFor(bands, bands, [&](int64_t band_begin, int64_t band_end) {
    for (int64_t band = band_begin; band < band_end; ++band) {
      const int row0 = edge[band], row1 = edge[band + 1];
      for (size_t k = 0; k < candidates.size(); ++k) {
        const Candidate& c = *candidates[k];
        if (c.y_hi < row0 || c.y_lo > row1) continue;
        const StarTruth& t = c.truth;
        const int centre_row = std::clamp(static_cast<int>(std::floor(t.y_px)), win.y0_px, win.y0_px + win.height_px - 1);
        const bool owner = centre_row >= row0 && centre_row < row1;
        RenderStamps(scene, c, win, row0, row1, owner ? &sums[k] : nullptr, &out.expected_star_e);
      }
    }
  });
  for (size_t k = 0; k < candidates.size(); ++k) {
    const StarTruth& t = candidates[k]->truth;
    const bool in_window = t.x_px >= win.x0_px && t.y_px >= win.y0_px &&
                           t.x_px <= win.x0_px + win.width_px && t.y_px <= win.y0_px + win.height_px;
    if (in_window && camera_.InsideDetector({t.x_px, t.y_px})) {
      StarTruth listed = t;
      listed.enclosed_fraction = sums[k].enclosed_g;
      if (sums[k].light_e > 0) {
        listed.centroid_x_px = sums[k].light_x / sums[k].light_e;
        listed.centroid_y_px = sums[k].light_y / sums[k].light_e;
      }
      (t.star_index >= 0 ? out.stars : out.extra_sources).push_back(listed);
    }
  }

  out.sky_e_per_px = sky_e_per_px;
  Image<float> light_e = out.expected_star_e;
  for (int y = 0; y < win.height_px; ++y) {
    for (int x = 0; x < win.width_px; ++x) {
      const int c = static_cast<int>(detector::ChannelAt(bayer, x + win.x0_px, y + win.y0_px));
      light_e.at(x, y) += static_cast<float>(out.sky_e_per_px[c]);
    }
  }

  for (const PixelHit& hit : scene.pixel_hits) {
    const int x = hit.x_px - win.x0_px, y = hit.y_px - win.y0_px;
    if (x >= 0 && y >= 0 && x < win.width_px && y < win.height_px) light_e.at(x, y) += static_cast<float>(hit.e);
  }

  detector::ExposureRequest exposure;
  exposure.exposure_s = scene.exposure_s;
  exposure.seed = request.seed;
  exposure.trial = request.trial;
  exposure.frame = request.frame;
  exposure.sensor_width_px = sensor_w;
  exposure.sensor_height_px = sensor_h;
  exposure.origin_x_px = win.x0_px;
  exposure.origin_y_px = win.y0_px;
  exposure.threads = request.threads;
  // The truth per pixel includes this sensor's PRNU and dark-current map.
  out.expected_e = detector_.ExpectedElectrons(light_e, exposure);
  out.frame = detector_.Expose(light_e, exposure);
  out.frame.meta.pitch_x_m = out.frame.meta.pitch_y_m = camera_.params().pitch_m;
  return out;
}

}  // namespace starsim::sim
