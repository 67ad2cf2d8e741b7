#include "sim/apparent_place.h"

#include <cmath>

#include <erfa.h>
#include <erfam.h>

#include "core/units.h"
#include "core/errors.h"

namespace starsim::sim {
namespace {

constexpr double kAuM = ERFA_DAU;
// eraLdsun's (and astropy's) deflection limiter φ²/2: the deflection is
// tapered to zero within φ = 4.9 arcmin of the Sun's centre, inside its disc.
constexpr double kDeflectionLimiter = 1e-6;

void ToArray(const Eigen::Vector3d& v, double out[3]) {
  out[0] = v.x(), out[1] = v.y(), out[2] = v.z();
}

Eigen::Vector3d FromArray(const double a[3]) { return Eigen::Vector3d(a[0], a[1], a[2]); }

}  // namespace

ApparentPlace::ApparentPlace(const Instant& t, const ObserverState& observer, double catalog_epoch_jyear)
    : instant_(t), observer_(observer), catalog_epoch_jyear_(catalog_epoch_jyear) {
  eraEpj2jd(catalog_epoch_jyear, &epoch1_jd1_, &epoch1_jd2_);
  double pvh[2][3], pvb[2][3];
  eraEpv00(t.tdb_jd1, t.tdb_jd2, pvh, pvb);  // status 1: date outside 1900-2100, excluded by Instant
  double pv[2][3];
  ToArray(observer.position_gcrs_m, pv[0]);
  ToArray(observer.velocity_gcrs_m_per_s, pv[1]);
  eraASTROM astrom;
  // Only the TDB date's PM interval (astrom.pmt) depends on date1/2; it is not used here.
  eraApcs(t.tdb_jd1, t.tdb_jd2, pv, pvb, pvh[0], &astrom);
  eb_au_ = FromArray(astrom.eb);
  eh_ = FromArray(astrom.eh);
  em_au_ = astrom.em;
  v_c_ = FromArray(astrom.v);
  bm1_ = astrom.bm1;
  earth_v_m_per_s_ = FromArray(pvb[1]) * (kAuM / ERFA_DAYSEC);
  STARSIM_CHECK_LT(v_c_.norm(), 1.0);
}

Eigen::Vector3d ApparentPlace::ApparentOfDirection(const Eigen::Vector3d& u_icrs) const {
  // A distant source: the Sun-to-source direction is the observer's.
  double p[3], e[3], pnat[3], v[3], ppr[3];
  ToArray(u_icrs.normalized(), p);
  ToArray(eh_, e);
  ToArray(v_c_, v);
  eraLd(1.0, p, p, e, em_au_, kDeflectionLimiter, pnat);
  eraAb(pnat, v, em_au_, bm1_, ppr);
  return FromArray(ppr).normalized();
}

ApparentPlace::Place ApparentPlace::Of(const Star& star) const {
  // 1. Space motion to the observation epoch (eraPmsafe wants dα/dt, not μα* = dα/dt cos δ).
  const double parallax_arcsec = star.parallax_rad > 0 ? star.parallax_rad / kRadPerArcsec : 0.0;
  const double cos_dec = std::cos(star.astrometry_dec_rad);
  const double pm_ra_rad_per_yr = cos_dec > 0 ? star.pm_ra_cosdec_rad_per_yr / cos_dec : 0.0;
  double ra2, dec2, pmr2, pmd2, px2, rv2;
  const bool moving = star.pm_ra_cosdec_rad_per_yr != 0 || star.pm_dec_rad_per_yr != 0 ||
                      (parallax_arcsec > 0 && star.radial_velocity_km_per_s != 0);
  Eigen::Vector3d u;
  if (moving) {
    const int status = eraPmsafe(star.astrometry_ra_rad, star.astrometry_dec_rad, pm_ra_rad_per_yr,
                                 star.pm_dec_rad_per_yr, parallax_arcsec,
                                 parallax_arcsec > 0 ? star.radial_velocity_km_per_s : 0.0, epoch1_jd1_,
                                 epoch1_jd2_, instant_.tdb_jd1, instant_.tdb_jd2, &ra2, &dec2, &pmr2, &pmd2, &px2,
                                 &rv2);
    STARSIM_CHECK(status >= 0);  // < 0 only for a system error; warnings (distance/velocity capped) are fine
    u = UnitVectorFromRaDec(ra2, dec2);
  } else {
    u = UnitVectorFromRaDec(star.astrometry_ra_rad, star.astrometry_dec_rad);
    px2 = parallax_arcsec;
  }
  // 2. Parallax: from the barycentre to the observer, at distance 1/ϖ au.
  Place place;
  place.barycentric = u;
  double q[3];
  if (parallax_arcsec > 0) {
    const double distance_au = 1.0 / (px2 * kRadPerArcsec);
    place.astrometric = (u * distance_au - eb_au_).normalized();
    // The Sun-to-star direction, for the deflection.
    ToArray((eh_ * em_au_ + place.astrometric * distance_au).normalized(), q);
  } else {
    place.astrometric = u;
    ToArray(u, q);
  }
  // 3. Deflection by the Sun, 4. aberration.
  double p[3], e[3], pnat[3], v[3], ppr[3];
  ToArray(place.astrometric, p);
  ToArray(eh_, e);
  ToArray(v_c_, v);
  eraLd(1.0, p, q, e, em_au_, kDeflectionLimiter, pnat);
  eraAb(pnat, v, em_au_, bm1_, ppr);
  place.apparent = FromArray(ppr).normalized();
  return place;
}

Eigen::Vector3d ApparentPlace::DirectionSeenAt(const Eigen::Vector3d& u_apparent) const {
  // Fixed point: the map is the identity plus a shift of ≤ 1e-4 rad varying by
  // ≤ 1e-4 per radian, so each step gains four digits.
  Eigen::Vector3d u = u_apparent.normalized();
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d miss = u_apparent.normalized() - ApparentOfDirection(u);
    u = (u + miss).normalized();
    if (miss.norm() < 1e-15) break;
  }
  return u;
}

double ApparentPlace::MaxShiftRad(double max_pm_rad_per_yr, double max_parallax_rad) const {
  const double years = std::fabs(instant_.JulianEpochTdb() - catalog_epoch_jyear_);
  // Aberration ≤ |v|/c (to first order; 1% covers the second), Sun deflection ≤ 1.75″ outside
  // the disc (2e-5 rad with margin), parallax ≤ ϖ |e_b|, proper motion with
  // perspective acceleration (≤ 50% more over centuries for the fastest stars).
  return 1.01 * v_c_.norm() + 2e-5 + max_parallax_rad * (eb_au_.norm() + 0.01) + 1.5 * max_pm_rad_per_yr * years;
}

}  // namespace starsim::sim
