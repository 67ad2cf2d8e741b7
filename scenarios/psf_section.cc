#include "scenarios/sections.h"

#include "optics/seidel.h"

namespace starsim::scenarios {

void ParsePsf(Section s, PsfSpec* p) {
  p->model = s.Choice("model", p->model, {"gaussian", "seidel"});
  if (p->model == "seidel") {
    // Hopkins wavefront coefficients, µm of optical path (optics/seidel.h);
    // the Fourier sampling rejects combinations too large to hold (naming the key).
    // Absent keys take the thesis prototype's values.
    const optics::SeidelLens d = optics::SeidelLens::ThesisPrototype();
    p->w020_m = d.w.w020_m, p->w040_m = d.w.w040_m, p->w131_m = d.w.w131_m, p->w222_m = d.w.w222_m,
    p->w220_m = d.w.w220_m, p->w311_m = d.w.w311_m, p->obscuration = d.obscuration, p->vignetting = d.vignetting;
    p->w020_m = 1e-6 * s.Number("w020_um", p->w020_m * 1e6, -100.0, 100.0);
    p->w040_m = 1e-6 * s.Number("w040_um", p->w040_m * 1e6, -100.0, 100.0);
    p->w131_m = 1e-6 * s.Number("w131_um", p->w131_m * 1e6, -100.0, 100.0);
    p->w222_m = 1e-6 * s.Number("w222_um", p->w222_m * 1e6, -100.0, 100.0);
    p->w220_m = 1e-6 * s.Number("w220_um", p->w220_m * 1e6, -100.0, 100.0);
    p->w311_m = 1e-6 * s.Number("w311_um", p->w311_m * 1e6, -1000.0, 1000.0);
    p->obscuration = s.Number("obscuration", p->obscuration, 0.0, 0.9);
    p->vignetting = s.Number("vignetting", p->vignetting, 0.0, 1.0);
    s.RejectUnknown({"model", "w020_um", "w040_um", "w131_um", "w222_um", "w220_um", "w311_um", "obscuration",
                     "vignetting"});
    return;
  }
  p->defocus_m = 1e-6 * s.Number("defocus_um", p->defocus_m * 1e6, -2000.0, 2000.0);
  p->extra_sigma_px = s.Number("extra_sigma_px", 0.0, 0.0, 50.0);
  p->sigma_px = s.Number("sigma_px", 0.0, 0.0, 50.0);
  p->sigma_x_px = s.Number("sigma_x_px", 0.0, 0.0, 50.0);
  p->sigma_y_px = s.Number("sigma_y_px", 0.0, 0.0, 50.0);
  p->rho = s.Number("rho", 0.0, -0.95, 0.95);
  s.RejectUnknown({"model", "defocus_um", "extra_sigma_px", "sigma_px", "sigma_x_px", "sigma_y_px", "rho"});
}

}  // namespace starsim::scenarios
