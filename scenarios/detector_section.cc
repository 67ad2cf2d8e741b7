#include "scenarios/sections.h"

namespace starsim::scenarios {

void ParseDetector(Section s, detector::DetectorParams* d) {
  const std::string bayer = s.Choice("bayer", "GRBG", {"GRBG", "RGGB", "GBRG", "BGGR", "MONO"});
  d->bayer = *detector::ParseBayerPattern(bayer);
  d->adc_bits = static_cast<int>(s.Integer("adc_bits", d->adc_bits, 1, 16));
  d->gain_dn_per_e = s.Number("gain_dn_per_e", d->gain_dn_per_e, 0.0, 1000.0, true);
  d->full_well_e = s.Number("full_well_e", d->full_well_e, 1.0, 1e7);
  d->black_level_dn = s.Number("black_level_dn", d->black_level_dn, 0.0, 65535.0);
  d->read_noise_e = s.Number("read_noise_e", d->read_noise_e, 0.0, 1e4);
  d->dark_current_e_per_s = s.Number("dark_current_e_per_s", d->dark_current_e_per_s, 0.0, 1e7);
  d->temperature_c = s.Number("temperature_c", d->temperature_c, -100.0, 150.0);
  s.RejectUnknown({"bayer", "adc_bits", "gain_dn_per_e", "full_well_e", "black_level_dn", "read_noise_e",
                   "dark_current_e_per_s", "temperature_c"});
}

}  // namespace starsim::scenarios
