// Apparent places of stars for one instant and observer (sim/apparent_place.h).
//
// A star tracker sees each star at its apparent (proper) direction: where
// the light arrives from, in the observer's non-rotating geocentric frame,
// the GCRS. Steps, in this order, per star (ERFA, the library astropy uses;
// the same sequence as astropy's ICRS -> GCRS with obsgeoloc/obsgeovel):
//
//  1. Space motion: the catalog's (α, δ, μα*, μδ, ϖ, v_r) at its epoch to
//     the barycentric direction at the observation's TDB (eraPmsafe:
//     rigorous uniform space motion, perspective acceleration included, with
//     the light-time of the star's motion). A star without a parallax is at
//     an infinite distance: its radial velocity has no effect.
//  2. Parallax: the direction from the observer, u·d − e_b (e_b the
//     observer's barycentric position, d = 1 au / ϖ). Steps 1-2 give the
//     *astrometric place* at the observation epoch.
//  3. Light deflection by the Sun (eraLd, the Sun as a point mass, with its
//     limiter near the Sun's centre): 4.07 mas at 90° from the Sun, 1.75″ at
//     the limb.
//  4. Aberration (eraAb: the special-relativistic formula, Explanatory
//     Supplement 2013 eq. 7.40, with the Sun's potential term), with the
//     observer's barycentric velocity v = v_Earth + v_observer: the Earth's
//     from eraEpv00 (VSOP87-based, mm/s-level, documented by ERFA), the
//     spacecraft's GCRS velocity (sim/observation.h). v/c sin θ: up to
//     20.5″ for the Earth's orbit, 5.3″ more for a 7.7 km/s orbit.
//
// The result is a GCRS direction. The attitude R_sensor_from_icrs maps it to
// sensor axes: GCRS axes are ICRS axes (the GCRS is the ICRS moved to the
// geocentre, without rotation), so the same rotation matrix serves.
//
// Neglected: deflection by the planets (Jupiter: 16 mas at its limb,
// falling as 1/impact distance) and by the Earth for an orbiting observer
// (0.57 mas for a ray grazing the limb); the change of the observer's
// velocity during one exposure (a 550-km orbit's velocity turns at
// n v = 8.4 m/s², moving the aberration by 5.8 mas/s: a 1-s exposure
// smears stars by ±2.9 mas about the place drawn at the reference time);
// time dilation and gravitational redshift. An explicit observer state is
// held fixed for every frame.
#pragma once

#include <Eigen/Core>

#include "sim/catalog.h"
#include "sim/observation.h"

namespace starsim::sim {

class ApparentPlace {
 public:
  // The astrometry parameters (eraApcs) of an observer with GCRS state
  // `observer` at instant t, for a catalog at Julian epoch catalog_epoch_jyear (TDB).
  ApparentPlace(const Instant& t, const ObserverState& observer, double catalog_epoch_jyear);

  struct Place {
    Eigen::Vector3d barycentric;  // step 1: ICRS direction from the barycentre at the epoch
    Eigen::Vector3d astrometric;  // steps 1-2: ICRS direction from the observer at the epoch
    Eigen::Vector3d apparent;     // steps 1-4: GCRS proper direction
  };
  Place Of(const Star& star) const;
  Eigen::Vector3d Apparent(const Star& star) const { return Of(star).apparent; }

  // Steps 3-4 for an ICRS direction from the observer (no space motion, no parallax).
  Eigen::Vector3d ApparentOfDirection(const Eigen::Vector3d& u_icrs) const;
  // The inverse: the ICRS direction whose apparent direction is u_apparent
  // (e.g. where a catalog-based solver will put a boresight); to 1e-12 rad.
  Eigen::Vector3d DirectionSeenAt(const Eigen::Vector3d& u_apparent) const;

  const Instant& instant() const { return instant_; }
  const ObserverState& observer() const { return observer_; }
  // Observer's barycentric position (au) and velocity (units of c), BCRS axes.
  const Eigen::Vector3d& observer_barycentric_position_au() const { return eb_au_; }
  const Eigen::Vector3d& observer_barycentric_velocity_c() const { return v_c_; }
  const Eigen::Vector3d& earth_barycentric_velocity_m_per_s() const { return earth_v_m_per_s_; }
  double sun_distance_au() const { return em_au_; }
  const Eigen::Vector3d& sun_to_observer_unit() const { return eh_; }
  double catalog_epoch_jyear() const { return catalog_epoch_jyear_; }

  // A bound on the angle between a star's catalog place at its epoch and its
  // apparent place, for stars of at most this proper motion and parallax.
  double MaxShiftRad(double max_pm_rad_per_yr, double max_parallax_rad) const;

 private:
  Instant instant_;
  ObserverState observer_;
  double catalog_epoch_jyear_ = 2000.0;
  double epoch1_jd1_ = 0, epoch1_jd2_ = 0;  // catalog epoch, TDB
  Eigen::Vector3d eb_au_, eh_, v_c_, earth_v_m_per_s_;
  double em_au_ = 1, bm1_ = 1;
};

}  // namespace starsim::sim
