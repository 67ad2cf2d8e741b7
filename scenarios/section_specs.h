// The psf and output sections of a scenario, in SI (scenarios/section_specs.h;
// keys in docs/scenario.md). Their own header so that the section parsers
// (scenarios/sections.h) do not depend on the whole scenario.
#pragma once

#include <string>

#include "sim/frame_files.h"

namespace starsim::scenarios {

struct PsfSpec {
  std::string model = "gaussian";  // "gaussian" (eq. 4.4) or "seidel" (optics/seidel.h)
  double defocus_m = 20e-6;
  double extra_sigma_px = 0.0;
  double sigma_px = 0.0;  // > 0 overrides the optics-derived width
  double sigma_x_px = 0.0, sigma_y_px = 0.0, rho = 0.0;  // explicit BVN, eq. 4.4
  // Seidel lens: Hopkins coefficients in metres of OPD; the same values as
  // optics::SeidelLens::ThesisPrototype(), which the parser uses for absent keys.
  double w020_m = 0.45e-6, w040_m = 0.05e-6, w131_m = 0.10e-6, w222_m = 0.20e-6, w220_m = 0.10e-6,
         w311_m = -4.5e-6;
  double obscuration = 0.0, vignetting = 0.0;
};

struct OutputSpec {
  std::string prefix = "frame";
  bool fits = true, exr = true, png16 = true, preview = true, truth = true;
  bool preview_markers = true;  // sky: circle the visible stars
  bool projector = false;       // lab: the projector images too
  sim::FrameFormats formats() const { return {fits, exr, png16, preview, truth}; }
};

}  // namespace starsim::scenarios
