#include "sim/sky_renderer.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "core/parallel.h"
#include "optics/spectrum.h"

namespace starsim::sim {
namespace {

constexpr double kArcsecPerRad = 180.0 / M_PI * 3600.0;
constexpr double kSolarBv = 0.65;

double PupilAreaM2(const optics::Camera& camera) {
  const double r = 0.5 * camera.params().aperture_diameter_m;
  return M_PI * r * r;
}

}  // namespace

SkyRenderer::SkyRenderer(const Catalog& catalog, const StarIndex& index, const optics::Camera& camera,
                         const optics::Psf& psf, const detector::DetectorModel& detector)
    : catalog_(catalog), index_(index), camera_(camera), psf_(psf), detector_(detector) {}

std::vector<StarTruth> SkyRenderer::ProjectStars(const SkyScene& scene, double margin_px) const {
  const Eigen::Matrix3d& R = scene.attitude.R_sensor_from_icrs();
  const Eigen::Vector3d boresight = scene.attitude.boresight_icrs();
  const double cone_rad = camera_.BoundingConeHalfAngleRad(margin_px) + 1e-3;
  const double pupil_m2 = PupilAreaM2(camera_);
  const auto& qe = detector_.params().qe;
  std::vector<StarTruth> out;
  for (int i : index_.QueryCone(boresight, cone_rad, scene.render_mag_limit)) {
    const Star& star = catalog_.stars[i];
    const auto p = camera_.PixelFromSensorDirection(R * star.u_icrs);
    if (!p || !camera_.InsideDetector(*p, margin_px)) continue;
    StarTruth t;
    t.star_index = i;
    t.x_px = p->x();
    t.y_px = p->y();
    const Eigen::Vector3d d = R * star.u_icrs;
    t.ideal_x_px = camera_.principal_point_px().x() + camera_.focal_length_px() * d.x() / d.z();
    t.ideal_y_px = camera_.principal_point_px().y() + camera_.focal_length_px() * d.y() / d.z();
    t.centroid_x_px = t.centroid_y_px = std::numeric_limits<double>::quiet_NaN();
    const auto rate = optics::ElectronRatePerChannel(optics::StarPhotonIrradiance(star.v_mag, star.b_v),
                                                     qe, pupil_m2, camera_.params().optics_transmission);
    for (int c = 0; c < 3; ++c) t.expected_e[c] = rate[c] * scene.exposure_s;
    out.push_back(t);
  }
  std::stable_sort(out.begin(), out.end(), [&](const StarTruth& a, const StarTruth& b) {
    return catalog_.stars[a.star_index].v_mag < catalog_.stars[b.star_index].v_mag;
  });
  return out;
}

void SkyRenderer::RenderStamps(const StarTruth& t, const Window& win, int row0, int row1, StampSums* sums,
                               Image<float>* image) const {
  const int sensor_w = camera_.params().width_px, sensor_h = camera_.params().height_px;
  const detector::BayerPattern bayer = detector_.params().bayer;
  const double b_v = catalog_.stars[t.star_index].b_v;
  // The mosaic's colour by pixel parity (ChannelAt once per 2×2 cell).
  int colour[2][2];
  for (int py = 0; py < 2; ++py) for (int px = 0; px < 2; ++px) colour[py][px] = static_cast<int>(detector::ChannelAt(bayer, px, py));
  for (int c = 0; c < 3; ++c) {
    // Skip channels with no light; mono sensors use the green channel only.
    if (t.expected_e[c] <= 0.0) continue;
    if (bayer == detector::BayerPattern::kMono && c != 1) continue;
    const optics::PsfStamp stamp = psf_.RenderStar(t.x_px, t.y_px, c, b_v);
    for (int j = 0; j < stamp.height; ++j) {
      const int y = stamp.y0 + j;
      const double* row = stamp.fraction.data() + static_cast<size_t>(j) * stamp.width;
      if (sums) {
        for (int i = 0; i < stamp.width; ++i) {
          const double e = row[i] * t.expected_e[c];
          sums->light_e += e;
          sums->light_x += e * (stamp.x0 + i + 0.5);
          sums->light_y += e * (y + 0.5);
          const int x = stamp.x0 + i;
          if (c == 1 && y >= 0 && y < sensor_h && x >= 0 && x < sensor_w) sums->enclosed_g += row[i];
        }
      }
      if (y < row0 || y >= row1) continue;
      for (int i = 0; i < stamp.width; ++i) {
        const int x = stamp.x0 + i;
        if (x < win.x0_px || x >= win.x0_px + win.width_px) continue;
        if (colour[y & 1][x & 1] != c) continue;
        image->at(x - win.x0_px, y - win.y0_px) += static_cast<float>(row[i] * t.expected_e[c]);
      }
    }
  }
}

SkyFrame SkyRenderer::Render(const SkyScene& scene, const RenderRequest& request) const {
  const int sensor_w = camera_.params().width_px, sensor_h = camera_.params().height_px;
  Window win = request.window;
  if (win.width_px == 0 || win.height_px == 0) win = {0, 0, sensor_w, sensor_h};
  STARSIM_CHECK(win.x0_px >= 0 && win.y0_px >= 0 && win.x0_px + win.width_px <= sensor_w &&
                win.y0_px + win.height_px <= sensor_h);
  const detector::BayerPattern bayer = detector_.params().bayer;

  SkyFrame out;
  out.expected_star_e = Image<float>(win.width_px, win.height_px, 0.0f);
  // Stars whose stamps can touch the detector are rendered; those whose
  // centres are on it are listed in the truth.
  const std::vector<StarTruth> candidates = ProjectStars(scene, psf_.SupportRadiusPx() + 1.0);
  const double reach_px = psf_.SupportRadiusPx() + 1.0;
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
  for (const StarTruth& t : candidates) {
    if (t.x_px + reach_px < win.x0_px || t.x_px - reach_px > win.x0_px + win.width_px) continue;
    const int r0 = std::clamp(static_cast<int>(std::floor(t.y_px - reach_px)) - win.y0_px, 0, win.height_px);
    const int r1 = std::clamp(static_cast<int>(std::ceil(t.y_px + reach_px)) - win.y0_px, 0, win.height_px);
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
        const StarTruth& t = candidates[k];
        // Stamp mode: a window renders only the stars whose stamps reach it.
        if (t.x_px + reach_px < win.x0_px || t.x_px - reach_px > win.x0_px + win.width_px ||
            t.y_px + reach_px < row0 || t.y_px - reach_px > row1)
          continue;
        const int centre_row = std::clamp(static_cast<int>(std::floor(t.y_px)), win.y0_px, win.y0_px + win.height_px - 1);
        const bool owner = centre_row >= row0 && centre_row < row1;
        RenderStamps(t, win, row0, row1, owner ? &sums[k] : nullptr, &out.expected_star_e);
      }
    }
  });
  for (size_t k = 0; k < candidates.size(); ++k) {
    const StarTruth& t = candidates[k];
    const bool in_window = t.x_px >= win.x0_px && t.y_px >= win.y0_px &&
                           t.x_px <= win.x0_px + win.width_px && t.y_px <= win.y0_px + win.height_px;
    if (in_window && camera_.InsideDetector({t.x_px, t.y_px})) {
      StarTruth listed = t;
      listed.enclosed_fraction = sums[k].enclosed_g;
      if (sums[k].light_e > 0) {
        listed.centroid_x_px = sums[k].light_x / sums[k].light_e;
        listed.centroid_y_px = sums[k].light_y / sums[k].light_e;
      }
      out.stars.push_back(listed);
    }
  }

  // Sky background: a V = μ source per arcsec², times the pixel's solid angle.
  if (std::isfinite(scene.sky_background_vmag_per_arcsec2)) {
    const double pixel_arcsec2 = std::pow(camera_.params().pitch_m / camera_.params().focal_length_m * kArcsecPerRad, 2);
    const double vmag_per_px = scene.sky_background_vmag_per_arcsec2 - 2.5 * std::log10(pixel_arcsec2);
    const auto rate = optics::ElectronRatePerChannel(optics::StarPhotonIrradiance(vmag_per_px, kSolarBv),
                                                     detector_.params().qe, PupilAreaM2(camera_),
                                                     camera_.params().optics_transmission);
    for (int c = 0; c < 3; ++c) out.sky_e_per_px[c] = rate[c] * scene.exposure_s;
  }
  Image<float> light_e = out.expected_star_e;
  for (int y = 0; y < win.height_px; ++y) {
    for (int x = 0; x < win.width_px; ++x) {
      const int c = static_cast<int>(detector::ChannelAt(bayer, x + win.x0_px, y + win.y0_px));
      light_e.at(x, y) += static_cast<float>(out.sky_e_per_px[c]);
    }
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
