// The sky renderer: catalog → attitude → lens → detector (sim/sky_renderer.h).
//
// For every catalog star in the camera's field:
//   u_sensor = R_sensor_from_icrs u_icrs                  (sim/attitude.h)
//   (x_px, y_px) = camera.PixelFromSensorDirection(u_sensor) (optics/camera.h)
//   e_c = t · A_pupil τ ∫ n(λ) QE_c(λ) dλ per channel       (core/spectrum.h)
// and the PSF stamp (optics/psf.h, for the star's B−V) spreads e_c over the pixels, each pixel
// taking the channel its Bayer filter passes. A uniform sky background in V
// mag/arcsec² (solar colour) adds to every pixel. The detector model turns
// the expected electrons into DN (detector/detector_model.h).
//
// A window (region of interest) renders only its pixels; they are bit-for-bit
// the same pixels as in the whole frame, since the PSF stamps are evaluated on
// the full-sensor grid and the random numbers are keyed by sensor pixel.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "core/image.h"
#include "detector/detector_model.h"
#include "detector/frame.h"
#include "optics/camera.h"
#include "optics/psf.h"
#include "sim/apparent_place.h"
#include "sim/attitude.h"
#include "sim/catalog.h"
#include "sim/star_index.h"

namespace starsim::sim {

// A source that is not in the catalog (a planet, a satellite: a false star
// for the star-ID software), at a fixed ICRS direction.
struct ExtraSource {
  Eigen::Vector3d u_icrs = Eigen::Vector3d::UnitZ();
  double v_mag = 0.0, b_v = 0.65;
};

// Electrons added to one sensor pixel (a cosmic-ray hit, an extra hot pixel).
struct PixelHit {
  int x_px = 0, y_px = 0;  // full-sensor pixel
  double e = 0.0;
};

struct SkyScene {
  // The attitude at the reference time t_ref: the middle of the first row's
  // exposure (the middle of every row's without a rolling shutter).
  Attitude attitude = Attitude::FromRaDecRoll(0, 0, 0);
  double exposure_s = 1.0;
  double render_mag_limit = 99.0;  // stars fainter than this are neither rendered nor listed
  // Sky background surface brightness, V mag per arcsec², solar colour;
  // +inf for none.
  double sky_background_vmag_per_arcsec2 = std::numeric_limits<double>::infinity();
  // Body rate ω in the sensor frame, rad/s: R_sensor_from_icrs(t) =
  // exp([ω]× (t − t_ref)) R(t_ref). Stars smear along their paths, each
  // pixel collecting exactly the light of its exposure interval (flux is
  // conserved).
  Eigen::Vector3d rate_sensor_rad_per_s = Eigen::Vector3d::Zero();
  // Rolling shutter: row r is exposed over [r·line_time, r·line_time + T].
  double line_time_s = 0.0;
  // Multiplies a catalog star's electrons (index into Catalog::stars): 0 for
  // a missing star, < 1 dimmed, 10^(−0.4 δm) for magnitude noise. Empty = 1.
  std::function<double(int star_index)> star_flux_scale;
  std::vector<ExtraSource> extra_sources;
  std::vector<PixelHit> pixel_hits;
  // When set, every catalog star is drawn at its apparent place for this
  // instant and observer (sim/apparent_place.h), a GCRS direction that the
  // attitude maps like an ICRS one; unset, at its catalog place u_icrs.
  std::optional<ApparentPlace> apparent_place;
};

struct Window {
  int x0_px = 0, y0_px = 0, width_px = 0, height_px = 0;  // width 0 = whole sensor
};

struct RenderRequest {
  uint64_t seed = 1;
  uint64_t trial = 0;
  uint64_t frame = 0;
  int threads = 0;
  Window window;
};

// The truth about one star whose image centre falls on the detector. Three
// positions, all continuous image coordinates on the full sensor: the ideal
// pinhole projection; the chief ray (x_px, y_px: the pinhole moved by the
// lens distortion, camera.distortion, which also carries the Seidel W311),
// where the PSF is centred; and the centroid of the light actually rendered
// (the chief ray plus e.g. coma's shift, 2 F# W131 H outward).
struct StarTruth {
  int star_index = 0;                  // into Catalog::stars; −1 − k for SkyScene::extra_sources[k]
  Eigen::Vector3d u_drawn = Eigen::Vector3d::UnitZ();  // direction drawn: apparent (GCRS) or catalog (ICRS) place
  double b_v = 0.65;                   // colour of the rendered spectrum
  double flux_scale = 1.0;             // SkyScene::star_flux_scale (expected_e includes it)
  double x_px = 0, y_px = 0;           // chief ray (distorted position)
  double ideal_x_px = 0, ideal_y_px = 0;        // pinhole, no distortion
  // Electron-weighted centroid of the star's pixel-integrated PSF stamps over
  // its R, G, B light, before the colour mosaic samples it (not clipped at
  // the detector edge); filled by Render, NaN from ProjectStars.
  double centroid_x_px = 0, centroid_y_px = 0;
  std::array<double, 3> expected_e{};  // R, G, B: all of the star's electrons, as if every pixel had that filter
  double enclosed_fraction = 0.0;      // of the stamp inside the detector
};

struct SkyFrame {
  detector::Frame frame;
  Image<float> expected_e;        // mean electrons per pixel: PRNU × (stars + sky) + dark map (before the full well)
  Image<float> expected_star_e;   // mean electrons per pixel from stars alone
  std::vector<StarTruth> stars;   // catalog stars centred on the window (the detector), brightest first
  std::vector<StarTruth> extra_sources;  // SkyScene::extra_sources centred on the window
  std::array<double, 3> sky_e_per_px{};  // background electrons per pixel per channel
};

class SkyRenderer {
 public:
  SkyRenderer(const Catalog& catalog, const StarIndex& index, const optics::Camera& camera,
              const optics::Psf& psf, const detector::DetectorModel& detector);

  SkyFrame Render(const SkyScene& scene, const RenderRequest& request) const;

  // Stamp mode: only the given windows, each a SkyFrame whose pixels are
  // bit-identical to the same pixels of the whole frame (same stars, same
  // random-number counters); the stars are projected once for all windows.
  std::vector<SkyFrame> RenderWindows(const SkyScene& scene, const RenderRequest& request,
                                      const std::vector<Window>& windows) const;

  // Electrons per second per channel of every catalog star through this
  // camera (what ProjectStars computes star by star); studies that render
  // many frames share one table (UseRateTable) instead.
  std::vector<std::array<double, 3>> ElectronRateTable(int threads) const;
  void UseRateTable(std::shared_ptr<const std::vector<std::array<double, 3>>> table) { rate_table_ = std::move(table); }

  // Stars of the catalog whose image centres fall within margin_px of the
  // detector, with their expected electrons (no pixels rendered).
  std::vector<StarTruth> ProjectStars(const SkyScene& scene, double margin_px) const;

 private:
  // A star's sums over its whole stamp, for the truth.
  struct StampSums {
    double enclosed_g = 0;                    // green fraction on the detector
    double light_e = 0, light_x = 0, light_y = 0;  // for the rendered centroid
  };
  // A star to render: its truth at t_ref, the image positions its light is
  // spread over (one without motion; sub-steps of ≤ 0.25 px along the smear
  // path with their time intervals), and the box its stamps can touch.
  struct PathStep {
    double x_px, y_px, t0_s, t1_s;
  };
  struct Candidate {
    StarTruth truth;
    std::vector<PathStep> path;
    double x_lo, x_hi, y_lo, y_hi;  // sensor pixels the stamps can reach
  };
  // Catalog stars and extra sources whose images can reach the detector
  // during the exposure (extras after the stars).
  std::vector<Candidate> Candidates(const SkyScene& scene) const;
  SkyFrame RenderWindow(const SkyScene& scene, const RenderRequest& request, const Window& win,
                        const std::vector<Candidate>& candidates, const std::array<double, 3>& sky_e_per_px) const;
  std::array<double, 3> SkyElectronsPerPixel(const SkyScene& scene) const;  // background, each channel
  // Adds the sensor rows [row0, row1) of a candidate's stamps, every channel
  // and every path step, to image (window coordinates); with sums, also its
  // truth over the whole stamps.
  void RenderStamps(const SkyScene& scene, const Candidate& c, const Window& win, int row0, int row1,
                    StampSums* sums, Image<float>* image) const;
  static void AddRowSums(const double* row, int x0, int width, int y, double e_c, double weight, bool count_enclosed,
                         int sensor_w, StampSums* sums);

  const Catalog& catalog_;
  const StarIndex& index_;
  const optics::Camera& camera_;
  const optics::Psf& psf_;
  const detector::DetectorModel& detector_;
  std::shared_ptr<const std::vector<std::array<double, 3>>> rate_table_;
  std::array<double, 3> RatePerS(int star_index) const;
  double max_pm_rad_per_yr_ = 0, max_parallax_rad_ = 0;  // over the catalog, to widen the cone for apparent places
};

}  // namespace starsim::sim
