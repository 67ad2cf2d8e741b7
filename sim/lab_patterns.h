// Test patterns for the lab projector (sim/lab_patterns.h): Dzamba (2009)
// sections 2.3.1–2.3.2, Table 2.2, section 2.4.2.
//
// Coordinates are continuous image coordinates of the LCD (pixel (i, j)
// centred at (i + 0.5, j + 0.5)); values are LCD drive values in [0, 1].
#pragma once

#include <cstddef>  // core/image.h uses size_t without including it
#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/image.h"

namespace starsim::sim {

// A bivariate-normal star spot, eq. 2.30–2.32 (docs/thesis-errata.md: exp(·), one
// σ for both axes and a correlation ρ = V_yx / σ²).
struct BvnSpot {
  Eigen::Vector2d centre_px;
  double sigma_px = 1.5;
  double rho = 0.0;         // (−1, 1)
  double amplitude = 1.0;   // peak of the continuous profile, in emitted-light units of [0, 1]
};

struct SpotOptions {
  double background = 0.0;   // light level everywhere else, [0, 1]
  // The LCD's response is value^γ: with linearize, values are the γ-th root
  // of the wanted light so the emitted light (not the drive value) is the
  // BVN. The thesis drew the BVN into the values directly.
  bool linearize = true;
  double gamma = 2.2;
};

// Draws the spots into a w × h image of drive values: each pixel gets
// amplitude · 2πσ²√(1−ρ²) · ∫_pixel P dA (eq. 2.30 integrated over the pixel:
// erf products for ρ = 0, 6 × 6 Gauss–Legendre otherwise), summed over
// spots, plus the background, clamped to [0, 1]. Throws std::invalid_argument
// for σ <= 0, |ρ| >= 1 or a non-finite centre.
Image<float> DrawBvnSpots(int width_px, int height_px, const std::vector<BvnSpot>& spots,
                          const SpotOptions& options = {});

// The pixel integral of eq. 2.30 over [x0, x1) × [y0, y1).
double BvnPixelIntegral(const BvnSpot& spot, double x0, double x1, double y0, double y1);

// Table 2.2 grids (docs/thesis-errata.md: columns × rows 8 × 6, 12 × 9, 16 × 12,
// 20 × 15 for the 4:3 projector), uniformly spaced so that the outer points
// span `span` (0.8) of the width and height, centred. Row-major order.
std::vector<Eigen::Vector2d> GridPoints(int width_px, int height_px, int columns, int rows, double span = 0.8);

// The mock triangle pattern of section 2.4.2: an equilateral triangle of
// circumradius radius_px about centre_px, rotated about the centre by
// 360° · step / steps (step = 0 .. steps − 1; the thesis used 100 steps).
// Vertex j is at angle rotation + 120° j from +x towards +y.
std::array<Eigen::Vector2d, 3> MockTriangle(const Eigen::Vector2d& centre_px, double radius_px, int step, int steps);

}  // namespace starsim::sim
