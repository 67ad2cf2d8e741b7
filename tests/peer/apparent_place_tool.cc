// Prints starsim's apparent places for the peer test apparent_astropy_test.py.
//
// Reads whitespace-separated lines from stdin, one star at one instant for
// one observer:
//   utc x_m y_m z_m vx_m_s vy_m_s vz_m_s epoch_jyear ra_deg dec_deg
//   pm_ra_cosdec_mas_yr pm_dec_mas_yr parallax_mas rv_km_s
// and writes one line per input: apparent RA and Dec (deg, GCRS), then the
// astrometric RA and Dec (deg, ICRS from the observer), %.12f.
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "sim/apparent_place.h"
#include "sim/attitude.h"

int main() {
  using namespace starsim::sim;
  constexpr double kDeg = M_PI / 180.0, kMas = kDeg / 3.6e6;
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream in(line);
    std::string utc;
    ObserverState obs;
    double epoch, ra, dec, pmra, pmdec, plx, rv;
    in >> utc >> obs.position_gcrs_m.x() >> obs.position_gcrs_m.y() >> obs.position_gcrs_m.z() >>
        obs.velocity_gcrs_m_per_s.x() >> obs.velocity_gcrs_m_per_s.y() >> obs.velocity_gcrs_m_per_s.z() >> epoch >>
        ra >> dec >> pmra >> pmdec >> plx >> rv;
    std::string why;
    const auto t = ParseIsoUtc(utc, &why);
    if (!in || !t) {
      std::fprintf(stderr, "apparent_place_tool: bad line: %s (%s)\n", line.c_str(), why.c_str());
      return 2;
    }
    Star s;
    s.astrometry_ra_rad = ra * kDeg;
    s.astrometry_dec_rad = dec * kDeg;
    s.pm_ra_cosdec_rad_per_yr = pmra * kMas;
    s.pm_dec_rad_per_yr = pmdec * kMas;
    s.parallax_rad = plx * kMas;
    s.radial_velocity_km_per_s = rv;
    const ApparentPlace ap(*t, obs, epoch);
    const ApparentPlace::Place p = ap.Of(s);
    double ra_p, dec_p, ra_a, dec_a;
    RaDecFromUnitVector(p.apparent, &ra_p, &dec_p);
    RaDecFromUnitVector(p.astrometric, &ra_a, &dec_a);
    std::printf("%.12f %.12f %.12f %.12f\n", ra_p / kDeg, dec_p / kDeg, ra_a / kDeg, dec_a / kDeg);
  }
  return 0;
}
