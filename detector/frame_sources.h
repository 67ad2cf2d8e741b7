// Calibration frame sources: dark and flat frames (detector/frame_sources.h).
//
// The detector calibrations (photon transfer, dark/FPN after Healey &
// Kondepudy) need frames without a sky: darks with the shutter closed, and
// flats under uniform or smoothly varying illumination, at any exposure
// and temperature. They go through the same noise chain as sky frames.
#pragma once

#include <array>
#include <vector>

#include "core/image.h"
#include "detector/detector_model.h"
#include "detector/frame.h"

namespace starsim::detector {

// Illumination of a flat: photo-electrons per second per pixel before PRNU,
//   rate(x, y) = rate_e_per_s · channel_gain[c] · (1 + gradient_x · u + gradient_y · v + curvature · (u² + v²) + ripples)
// with u, v in [−1/2, 1/2] across the full sensor and c the pixel's colour.
// channel_gain models a lamp whose spectrum the R, G, B filters weigh
// differently; the gradient and curvature model a calibration card lit
// unevenly (Dzamba 2009 section 3.2.3 wants it smooth over W pixels).
// Texture of the card, a plane wave in sensor pixels: the shape factor gets
// amplitude · cos(2π (x cos θ + y sin θ) / period_px + phase_rad).
struct Ripple {
  double amplitude = 0.0, period_px = 400.0, angle_rad = 0.0, phase_rad = 0.0;
};

struct FlatIllumination {
  double rate_e_per_s = 1000.0;
  std::array<double, 3> channel_gain = {1.0, 1.0, 1.0};  // R, G, B
  double gradient_x = 0.0, gradient_y = 0.0, curvature = 0.0;
  std::vector<Ripple> ripples;
};

// The expected photo-electrons per pixel of a window for an exposure.
Image<float> FlatLightElectrons(const FlatIllumination& illumination, BayerPattern bayer, double exposure_s,
                                int width_px, int height_px, const ExposureRequest& window);

Frame ExposeFlat(const DetectorModel& detector, const FlatIllumination& illumination, int width_px,
                 int height_px, const ExposureRequest& request);

}  // namespace starsim::detector
