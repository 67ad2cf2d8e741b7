// The sky renderer: catalog → attitude → lens → detector (sim/sky_renderer.h).
//
// For every catalog star in the camera's field:
//   u_sensor = R_sensor_from_icrs u_icrs                  (sim/attitude.h)
//   (x_px, y_px) = camera.PixelFromSensorDirection(u_sensor) (optics/camera.h)
//   e_c = t · A_pupil τ ∫ n(λ) QE_c(λ) dλ per channel       (optics/spectrum.h)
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
#include <limits>
#include <optional>
#include <vector>

#include "core/image.h"
#include "detector/detector_model.h"
#include "detector/frame.h"
#include "optics/camera.h"
#include "optics/psf.h"
#include "sim/attitude.h"
#include "sim/catalog.h"
#include "sim/star_index.h"

namespace starsim::sim {

struct SkyScene {
  Attitude attitude = Attitude::FromRaDecRoll(0, 0, 0);
  double exposure_s = 1.0;
  double render_mag_limit = 99.0;  // stars fainter than this are neither rendered nor listed
  // Sky background surface brightness, V mag per arcsec², solar colour;
  // +inf for none.
  double sky_background_vmag_per_arcsec2 = std::numeric_limits<double>::infinity();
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
  int star_index = 0;                  // into Catalog::stars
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
  std::vector<StarTruth> stars;   // centres on the window (the detector), brightest first
  std::array<double, 3> sky_e_per_px{};  // background electrons per pixel per channel
};

class SkyRenderer {
 public:
  SkyRenderer(const Catalog& catalog, const StarIndex& index, const optics::Camera& camera,
              const optics::Psf& psf, const detector::DetectorModel& detector);

  SkyFrame Render(const SkyScene& scene, const RenderRequest& request) const;

  // Stars of the catalog whose image centres fall within margin_px of the
  // detector, with their expected electrons (no pixels rendered).
  std::vector<StarTruth> ProjectStars(const SkyScene& scene, double margin_px) const;

 private:
  // A star's sums over its whole stamp, for the truth.
  struct StampSums {
    double enclosed_g = 0;                    // green fraction on the detector
    double light_e = 0, light_x = 0, light_y = 0;  // for the rendered centroid
  };
  // Adds the sensor rows [row0, row1) of star t's stamps, every channel, to
  // image (window coordinates); with sums, also its truth over the whole stamp.
  void RenderStamps(const StarTruth& t, const Window& win, int row0, int row1, StampSums* sums,
                    Image<float>* image) const;

  const Catalog& catalog_;
  const StarIndex& index_;
  const optics::Camera& camera_;
  const optics::Psf& psf_;
  const detector::DetectorModel& detector_;
};

}  // namespace starsim::sim
