#include "scenarios/sections.h"

namespace starsim::scenarios {

void ParsePsf(Section s, PsfSpec* p) {
  s.Choice("model", "gaussian", {"gaussian"});
  p->defocus_m = 1e-6 * s.Number("defocus_um", p->defocus_m * 1e6, -2000.0, 2000.0);
  p->extra_sigma_px = s.Number("extra_sigma_px", 0.0, 0.0, 50.0);
  p->sigma_px = s.Number("sigma_px", 0.0, 0.0, 50.0);
  p->sigma_x_px = s.Number("sigma_x_px", 0.0, 0.0, 50.0);
  p->sigma_y_px = s.Number("sigma_y_px", 0.0, 0.0, 50.0);
  p->rho = s.Number("rho", 0.0, -0.95, 0.95);
  s.RejectUnknown({"model", "defocus_um", "extra_sigma_px", "sigma_px", "sigma_x_px", "sigma_y_px", "rho"});
}

}  // namespace starsim::scenarios
