#include "scenarios/sections.h"

namespace starsim::scenarios {

// Omitted keys keep `current` (the embedded default rig's values).
optics::DistortionParams ParseDistortion(Section d, const optics::DistortionParams& current) {
  optics::DistortionParams dp = current;
  const char* names[] = {"none", "thesis_radial", "brown_conrady"};
  const std::string model = d.Choice("model", names[static_cast<int>(current.model)], {"none", "thesis_radial", "brown_conrady"});
  dp.model = model == "none" ? optics::DistortionModel::kNone
             : model == "thesis_radial" ? optics::DistortionModel::kThesisRadial
                                        : optics::DistortionModel::kBrownConrady;
  dp.k = d.Number("k", dp.k, -1.0, 1.0);
  dp.k1 = d.Number("k1", dp.k1, -1.0, 1.0);
  dp.k2 = d.Number("k2", dp.k2, -10.0, 10.0);
  dp.k3 = d.Number("k3", dp.k3, -100.0, 100.0);
  dp.p1 = d.Number("p1", dp.p1, -0.1, 0.1);
  dp.p2 = d.Number("p2", dp.p2, -0.1, 0.1);
  const auto center = d.NumberList("center_px", 2, -1e5, 1e5);
  if (!center.empty()) {
    dp.center_x_px = center[0];
    dp.center_y_px = center[1];
  }
  d.RejectUnknown({"model", "k", "k1", "k2", "k3", "p1", "p2", "center_px"});
  return dp;
}

// The `camera:` section of sky and lab scenarios (docs/scenario.md).
void ParseCamera(Section s, optics::CameraParams* c) {
  c->width_px = static_cast<int>(s.Integer("width_px", c->width_px, 1, 65536));
  c->height_px = static_cast<int>(s.Integer("height_px", c->height_px, 1, 65536));
  c->pitch_m = 1e-6 * s.Number("pitch_um", c->pitch_m * 1e6, 0.1, 100.0);
  c->focal_length_m = 1e-3 * s.Number("focal_length_mm", c->focal_length_m * 1e3, 0.5, 10000.0);
  c->aperture_diameter_m = 1e-3 * s.Number("aperture_mm", c->aperture_diameter_m * 1e3, 0.01, 5000.0);
  c->optics_transmission = s.Number("transmission", c->optics_transmission, 0.0, 1.0, true);
  const auto pp = s.NumberList("principal_point_px", 2, -1e5, 1e5);
  if (!pp.empty()) {
    c->principal_x_px = pp[0];
    c->principal_y_px = pp[1];
  }
  c->distortion = ParseDistortion(s.Child("distortion"), c->distortion);
  s.RejectUnknown({"width_px", "height_px", "pitch_um", "focal_length_mm", "aperture_mm", "transmission",
                   "principal_point_px", "distortion"});
}

}  // namespace starsim::scenarios
