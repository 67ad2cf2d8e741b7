// Detection on the default scenario (issue 5, acceptance 3), on its central
// quarter (1296 × 972 px) over 8 frames to stay fast; the full-frame,
// 100-frame run is `starsim study detection --frames 100` (docs/centroiding.md).
// Acceptance: >= 99 % of stars with SNR >= 10 found, <= 1 false detection per
// frame. The frames come from the simulator (scenarios), the detector sees
// only detector::Frame.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "calib/cramer_rao.h"
#include "calib/detection.h"
#include "core/spectrum.h"
#include "scenarios/run_sky.h"
#include "scenarios/scenario.h"

namespace starsim::calib {
namespace {

TEST(DetectionOnDefaultScenario, CompleteAboveSnr10AndFewFalse) {
  scenarios::SkyScenario sc = scenarios::DefaultSkyScenario();
  sc.window = {648, 486, 1296, 972};
  sc.threads = 1;
  const scenarios::SkyPipeline pipe(sc);
  // The scenario's PSF, rebuilt for the bound (the Gaussian defocus model of scenarios/run_sky.cc).
  const auto wl = starsim::EffectiveWavelengthNm(starsim::StarPhotonIrradiance(0.0, 0.65), sc.detector.qe);
  const optics::GaussianPsf psf(optics::GaussianPsfFromDefocus(sc.psf.defocus_m, pipe.camera().f_number(),
                                                               pipe.camera().params().pitch_m, wl, sc.psf.extra_sigma_px));
  const int frames = 8, margin = 5;
  int eligible = 0, found = 0, false_det = 0, all_true = 0, isolated = 0, isolated_found = 0;
  for (int f = 0; f < frames; ++f) {
    const sim::SkyFrame sky = pipe.RenderFrame(static_cast<uint64_t>(f));
    const DetectionResult det = DetectStars(sky.frame, DetectionOptions{});
    auto inside = [&](double x, double y) {
      return x >= sc.window.x0_px + margin && y >= sc.window.y0_px + margin &&
             x <= sc.window.x0_px + sc.window.width_px - margin && y <= sc.window.y0_px + sc.window.height_px - margin;
    };
    for (const sim::StarTruth& s : sky.stars) {
      if (!inside(s.x_px, s.y_px)) continue;
      ++all_true;
      CrbRequest q;
      q.x_px = s.x_px, q.y_px = s.y_px, q.star_e = s.expected_e;
      for (int c = 0; c < 3; ++c) q.background_e[c] = sky.sky_e_per_px[c] + sc.detector.dark_current_e_per_s * sc.exposure_s;
      q.read_noise_e = sc.detector.read_noise_e;
      q.gain_dn_per_e = sc.detector.gain_dn_per_e;
      if (CentroidCramerRao(psf, q).snr < 10) continue;
      ++eligible;
      bool hit = false;
      for (const Detection& d : det.stars) hit = hit || std::hypot(d.x_px - s.x_px, d.y_px - s.y_px) < 2.0;
      found += hit;
      // Resolvable: no other star within 4 px (3.5 σ of the PSF); the
      // Trapezium in this window is four catalog stars within 4 px.
      bool alone = true;
      for (const sim::StarTruth& o : sky.stars) alone = alone && (&o == &s || std::hypot(o.x_px - s.x_px, o.y_px - s.y_px) >= 4.0);
      isolated += alone, isolated_found += alone && hit;
      if (!hit && std::getenv("STARSIM_DEBUG")) {
        double dd = 1e9, ds = 1e9;
        for (const Detection& d : det.stars) dd = std::min(dd, std::hypot(d.x_px - s.x_px, d.y_px - s.y_px));
        for (const sim::StarTruth& o : sky.stars) {
          if (&o != &s) ds = std::min(ds, std::hypot(o.x_px - s.x_px, o.y_px - s.y_px));
        }
        std::printf("missed: snr %.1f at %.1f %.1f, nearest detection %.1f px, nearest star %.1f px, noise %.2f\n",
                    CentroidCramerRao(psf, q).snr, s.x_px, s.y_px, dd, ds, det.noise_e);
      }
    }
    for (const Detection& d : det.stars) {
      if (!inside(d.x_px, d.y_px)) continue;
      bool real = false;
      for (const sim::StarTruth& s : sky.stars) real = real || std::hypot(d.x_px - s.x_px, d.y_px - s.y_px) < 3.0;
      false_det += !real;
    }
  }
  std::printf("%d frames: %d stars inside, %d with SNR >= 10, %d found (%.2f %%), %d false (%.2f per frame)\n", frames,
              all_true, eligible, found, 100.0 * found / std::max(eligible, 1), false_det, double(false_det) / frames);
  std::printf("stars with no neighbour within 4 px: %d, found %d (%.2f %%)\n", isolated, isolated_found,
              100.0 * isolated_found / std::max(isolated, 1));
  ASSERT_GT(eligible, 50);
  EXPECT_GE(isolated_found, 0.99 * isolated);
  // Every star counts, blends too; "found" = a detection within 2 px, so an
  // unresolved blend (the Trapezium: four catalog stars within 1 px) counts
  // as found through its one detection (docs/centroiding.md).
  EXPECT_GE(found, 0.99 * eligible);
  EXPECT_LE(false_det, frames);
}

}  // namespace
}  // namespace starsim::calib
