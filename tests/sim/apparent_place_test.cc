// Observation time, observer motion and apparent place against analytic
// limits (sim/observation.h, sim/apparent_place.h). The peer comparison with
// astropy is tests/peer/apparent_astropy_test.py.
#include "sim/apparent_place.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/units.h"
#include "sim/attitude.h"
#include "sim/sky_renderer.h"
#include "sim/star_index.h"

namespace starsim::sim {
namespace {
constexpr double kAuM = 1.495978707e11;  // IAU 2012
constexpr double kC = 299792458.0;

Instant Utc(int y, int mo, int d, int h, int mi, double s) {
  const auto t = InstantFromUtc(y, mo, d, h, mi, s);
  EXPECT_TRUE(t.has_value());
  return *t;
}

double SecondsBetween(double a1, double a2, double b1, double b2) { return ((b1 - a1) + (b2 - a2)) * 86400.0; }

// ------------------------------------------------------------------- time

TEST(Observation, LeapSecondsGiveTtMinusUtc) {
  // TAI − UTC = 36 s from 2015-07-01, 37 s from 2017-01-01; TT = TAI + 32.184 s.
  // (ERFA's UTC quasi-JD stretches the leap second's day to 86401 s, so
  // quasi-JD differences are seconds only on other days.)
  const Instant day_before = Utc(2016, 12, 30, 12, 0, 0.0);
  const Instant before = Utc(2016, 12, 31, 23, 59, 59.0);
  const Instant after = Utc(2017, 1, 1, 0, 0, 0.0);
  EXPECT_NEAR(SecondsBetween(day_before.utc_jd1, day_before.utc_jd2, day_before.tt_jd1, day_before.tt_jd2), 68.184,
              1e-6);
  EXPECT_NEAR(SecondsBetween(after.utc_jd1, after.utc_jd2, after.tt_jd1, after.tt_jd2), 69.184, 1e-6);
  EXPECT_DOUBLE_EQ(before.TtMinusUtcS(), 68.184);
  EXPECT_DOUBLE_EQ(after.TtMinusUtcS(), 69.184);
  EXPECT_DOUBLE_EQ(Utc(2025, 3, 20, 0, 0, 0).TtMinusUtcS(), 69.184);
  EXPECT_DOUBLE_EQ(Utc(1990, 6, 1, 0, 0, 0).TtMinusUtcS(), 57.184);  // TAI − UTC = 25 s in 1990
  // 23:59:59 to 00:00:00 across the leap second is 2 SI seconds.
  EXPECT_NEAR(SecondsBetween(before.tai_jd1, before.tai_jd2, after.tai_jd1, after.tai_jd2), 2.0, 1e-6);
  EXPECT_EQ(AddSeconds(before, 1.0).IsoUtc(), "2016-12-31T23:59:60.000000Z");
  EXPECT_EQ(AddSeconds(before, 2.0).IsoUtc(), "2017-01-01T00:00:00.000000Z");
  // TDB − TT is periodic, within ±1.7 ms.
  EXPECT_LT(std::fabs(SecondsBetween(after.tt_jd1, after.tt_jd2, after.tdb_jd1, after.tdb_jd2)), 1.7e-3);
}

TEST(Observation, ParsesIso8601AndRejectsBadTimes) {
  std::string why;
  const auto t = ParseIsoUtc("2025-03-20T12:34:56.25Z", &why);
  ASSERT_TRUE(t) << why;
  EXPECT_EQ(t->IsoUtc(), "2025-03-20T12:34:56.250000Z");
  EXPECT_TRUE(ParseIsoUtc("2016-12-31T23:59:60.5", &why)) << why;  // inside the leap second
  for (const char* bad : {"2025-03-20", "2025-3-20T12:00:00", "2025-02-30T00:00:00", "2025-03-20T24:00:00",
                          "2025-03-20T12:60:00", "2025-03-20T12:00:60", "2017-12-31T23:59:60",
                          "1969-07-20T20:17:40", "2101-01-01T00:00:00", "2025-03-20T12:00:00+01:00",
                          "2025-03-20T12:00:00.Z", "noon"}) {
    EXPECT_FALSE(ParseIsoUtc(bad, &why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
}

// ---------------------------------------------------------------- observer

TEST(Observation, CircularOrbitIsKeplerian) {
  CircularOrbit orbit;
  orbit.altitude_m = 550e3;
  orbit.inclination_rad = 97.6 * kRadPerDeg;
  orbit.raan_rad = 40 * kRadPerDeg;
  orbit.argument_of_latitude_rad = 10 * kRadPerDeg;
  const double r = kEarthEquatorialRadiusM + 550e3;
  const double v = std::sqrt(3.986004418e14 / r);
  const double period_s = 2 * M_PI * r / v;
  for (double t : {0.0, 0.13 * period_s, 0.5 * period_s, 1.0 * period_s}) {
    const ObserverState s = orbit.StateAt(t);
    EXPECT_NEAR(s.position_gcrs_m.norm(), r, 1e-6);
    EXPECT_NEAR(s.velocity_gcrs_m_per_s.norm(), v, 1e-9);
    EXPECT_NEAR(s.position_gcrs_m.dot(s.velocity_gcrs_m_per_s) / (r * v), 0.0, 1e-12);
    // The orbit normal is fixed: i from the z axis, the node at RA Ω.
    const Eigen::Vector3d h = s.position_gcrs_m.cross(s.velocity_gcrs_m_per_s).normalized();
    EXPECT_NEAR(std::acos(h.z()), orbit.inclination_rad, 1e-12);
    EXPECT_NEAR(std::atan2(h.x(), -h.y()), orbit.raan_rad, 1e-12);
  }
  // Back where it started after one period; opposite after half of one.
  EXPECT_LT((orbit.StateAt(period_s).position_gcrs_m - orbit.StateAt(0).position_gcrs_m).norm(), 1e-6);
  EXPECT_LT((orbit.StateAt(0.5 * period_s).position_gcrs_m + orbit.StateAt(0).position_gcrs_m).norm(), 1e-6);
  // At t0 the argument of latitude is u0: at the node (RA Ω, z = 0) for u0 = 0.
  orbit.argument_of_latitude_rad = 0;
  const Eigen::Vector3d p0 = orbit.StateAt(0).position_gcrs_m / r;
  EXPECT_NEAR(p0.z(), 0.0, 1e-15);
  EXPECT_NEAR(std::atan2(p0.y(), p0.x()), orbit.raan_rad, 1e-12);
}

TEST(Observation, FramesAdvanceByTheInterval) {
  Observation obs;
  obs.t0 = Utc(2025, 3, 20, 12, 0, 0);
  obs.frame_interval_s = 0.1;
  obs.observer.model = Observer::Model::kCircularOrbit;
  obs.observer.orbit.altitude_m = 550e3;
  const Instant t7 = obs.FrameTime(7);
  EXPECT_NEAR(SecondsBetween(obs.t0.tt_jd1, obs.t0.tt_jd2, t7.tt_jd1, t7.tt_jd2), 0.7, 1e-6);
  EXPECT_EQ(t7.IsoUtc(), "2025-03-20T12:00:00.700000Z");
  EXPECT_LT((obs.ObserverAt(7).position_gcrs_m - obs.observer.orbit.StateAt(0.7).position_gcrs_m).norm(), 1e-9);
}

// --------------------------------------------------------- apparent place

Star Fixed(const Eigen::Vector3d& u) {
  Star s;
  s.u_icrs = u.normalized();
  RaDecFromUnitVector(s.u_icrs, &s.astrometry_ra_rad, &s.astrometry_dec_rad);
  s.ra_rad = s.astrometry_ra_rad;
  s.dec_rad = s.astrometry_dec_rad;
  return s;
}

// The first-order closed forms: aberration moves p towards the apex by
// β sin θ (the tangential part of β = v/c); the Sun deflects it away from the
// Sun by (2GM/c² r)(e − (p·e)p)/(1 + p·e), e the Sun-to-observer unit vector
// (Misner, Thorne & Wheeler 1973, eq. 40.6; 2GM/c² au = 1.974e-8 rad).
Eigen::Vector3d FirstOrderShift(const ApparentPlace& ap, const Eigen::Vector3d& p) {
  const Eigen::Vector3d beta = ap.observer_barycentric_velocity_c();
  const Eigen::Vector3d e = ap.sun_to_observer_unit();
  const double schwarzschild_over_au = 2953.25008 / kAuM;
  const Eigen::Vector3d deflection =
      schwarzschild_over_au / ap.sun_distance_au() * (e - p.dot(e) * p) / (1.0 + p.dot(e));
  return (beta - beta.dot(p) * p) + deflection;
}

void ExpectAberrationClosedForm(const ApparentPlace& ap, const char* what) {
  const Eigen::Vector3d beta = ap.observer_barycentric_velocity_c();
  const Eigen::Vector3d apex = beta.normalized();
  // ŵ ⟂ apex and ⟂ the Sun: every direction in the apex-ŵ plane is ~90° from
  // the Sun, where the deflection (4.07 mas) is ⟂ to the aberration.
  const Eigen::Vector3d w = apex.cross(ap.sun_to_observer_unit()).normalized();
  for (double theta_deg : {10.0, 30.0, 60.0, 90.0, 120.0, 150.0, 170.0}) {
    const double th = theta_deg * kRadPerDeg;
    // The boresight: an apparent direction, and the catalog direction seen there.
    const Eigen::Vector3d b = std::cos(th) * apex + std::sin(th) * w;
    const Eigen::Vector3d c = ap.DirectionSeenAt(b);
    const Eigen::Vector3d shift = b - c;
    const double closed = beta.norm() * std::sin(AngleBetweenRad(apex, c));
    // Second-order terms are β cos θ (1e-4) of the first: 1e-3 of v/c sin θ.
    EXPECT_LT((shift - FirstOrderShift(ap, c)).norm(), 1e-3 * closed) << what << " θ = " << theta_deg;
    // |shift| = v/c sin θ (the deflection, ⟂ to it here, adds in quadrature: < 1e-7 of it).
    EXPECT_NEAR(shift.norm(), closed, 1e-3 * closed) << what << " θ = " << theta_deg;
    // Towards the apex: the aberration part lies along the apex's tangent direction.
    const Eigen::Vector3d tangent_apex = (apex - apex.dot(c) * c).normalized();
    const Eigen::Vector3d aberration = shift - (FirstOrderShift(ap, c) - (beta - beta.dot(c) * c));
    EXPECT_LT(AngleBetweenRad(aberration.normalized(), tangent_apex), 1e-3) << what << " θ = " << theta_deg;
    // ApparentOfDirection inverts DirectionSeenAt.
    EXPECT_LT((ap.ApparentOfDirection(c) - b).norm(), 1e-12);
  }
}

TEST(ApparentPlace, AberrationOfTheBoresightIsVOverCSinTheta) {
  const Instant t = Utc(2025, 3, 20, 12, 0, 0);
  const ApparentPlace geocentre(t, ObserverState{}, 2000.0);
  ExpectAberrationClosedForm(geocentre, "geocentre");
  CircularOrbit leo;
  leo.altitude_m = 550e3;
  leo.inclination_rad = 53 * kRadPerDeg;
  const ApparentPlace orbit(t, leo.StateAt(0), 2000.0);
  ExpectAberrationClosedForm(orbit, "550-km orbit");
}

TEST(ApparentPlace, AnnualAberrationAveragesTheConstantOfAberration) {
  // κ = 2π a / (c P sqrt(1 − e²)) with a = 1 au, P = 365.25636 d (sidereal
  // year), e = 0.0167: 20.4955″ (IAU 1976: 20.49552″). The barycentric
  // speed of the Earth includes the Sun's wobble (≤ 13 m/s, 4e-4 of it).
  const double kappa_rad = 2 * M_PI * kAuM / (kC * 365.25636 * 86400.0 * std::sqrt(1 - 0.0167 * 0.0167));
  EXPECT_NEAR(kappa_rad / kRadPerArcsec, 20.4955, 1e-3);
  const Instant t0 = Utc(2025, 1, 1, 0, 0, 0);
  double sum = 0, lo = 1, hi = 0;
  const int days = 365;
  for (int d = 0; d < days; ++d) {
    const ApparentPlace ap(AddSeconds(t0, d * 86400.0), ObserverState{}, 2000.0);
    const double beta = ap.observer_barycentric_velocity_c().norm();
    sum += beta, lo = std::min(lo, beta), hi = std::max(hi, beta);
  }
  EXPECT_NEAR(sum / days, kappa_rad, 1e-3 * kappa_rad);
  // Perihelion and aphelion: κ (1 ± e) within the Sun's wobble.
  EXPECT_NEAR(hi, kappa_rad * 1.0167, 1e-3 * kappa_rad);
  EXPECT_NEAR(lo, kappa_rad * 0.9833, 1e-3 * kappa_rad);
}

TEST(ApparentPlace, LowOrbitAddsItsOwnAberration) {
  // A 7.7 km/s orbit (altitude 350 km) adds v/c = 5.30″ at 90° from its velocity.
  CircularOrbit leo;
  leo.altitude_m = 350e3;
  const double v = leo.SpeedMPerS();
  EXPECT_NEAR(v, 7700.0, 10.0);
  EXPECT_NEAR(v / kC / kRadPerArcsec, 5.30, 0.01);
  const Instant t = Utc(2025, 6, 1, 3, 0, 0);
  const ApparentPlace geocentre(t, ObserverState{}, 2000.0);
  const ApparentPlace orbit(t, leo.StateAt(0), 2000.0);
  const Eigen::Vector3d vhat = leo.StateAt(0).velocity_gcrs_m_per_s.normalized();
  const Eigen::Vector3d p = leo.StateAt(0).position_gcrs_m.normalized();  // ⟂ to the velocity
  const Star star = Fixed(p);
  const Eigen::Vector3d extra = orbit.Apparent(star) - geocentre.Apparent(star);
  // The relativistic cross term with the Earth's velocity is 1e-4 of it.
  EXPECT_NEAR(extra.norm(), v / kC, 2e-4 * v / kC);
  EXPECT_GT(extra.normalized().dot(vhat), 1.0 - 1e-6);
}

TEST(ApparentPlace, FrameToFrameOrbitalAberrationReverses) {
  // Half an orbit later the spacecraft's velocity is reversed: the shift it
  // adds to a star perpendicular to the orbit plane flips (2 v/c between frames).
  Observation obs;
  obs.t0 = Utc(2025, 9, 1, 0, 0, 0);
  obs.observer.model = Observer::Model::kCircularOrbit;
  obs.observer.orbit.altitude_m = 550e3;
  obs.observer.orbit.inclination_rad = 97.6 * kRadPerDeg;
  const CircularOrbit& o = obs.observer.orbit;
  obs.frame_interval_s = M_PI / o.MeanMotionRadPerS();
  const Eigen::Vector3d normal = o.StateAt(0).position_gcrs_m.cross(o.StateAt(0).velocity_gcrs_m_per_s).normalized();
  const Star star = Fixed(normal);
  Eigen::Vector3d extra[2];
  for (int k = 0; k < 2; ++k) {
    const ApparentPlace orbit(obs.FrameTime(k), obs.ObserverAt(k), 2000.0);
    const ApparentPlace geocentre(obs.FrameTime(k), ObserverState{}, 2000.0);
    extra[k] = orbit.Apparent(star) - geocentre.Apparent(star);
  }
  const double beta = o.SpeedMPerS() / kC;
  EXPECT_NEAR((extra[0] - extra[1]).norm(), 2 * beta, 2e-4 * beta);
  EXPECT_NEAR((extra[0] + extra[1]).norm(), 0.0, 2e-4 * beta);
}

TEST(ApparentPlace, ArcturusProperMotionOver27Years) {
  // Hipparcos (ESA 1997) HIP 69673 at J1991.25: μα* = −1093.45, μδ = −1999.40 mas/yr,
  // ϖ = 88.85 mas; radial velocity −5.2 km/s. Over 27 yr it moves 27 μ = 61.53″;
  // perspective acceleration changes μ by 2 v_r t / d = 2.5e-5 of it (1.5 mas).
  Star arcturus;
  arcturus.astrometry_ra_rad = 213.91811403 * kRadPerDeg;
  arcturus.astrometry_dec_rad = 19.18726997 * kRadPerDeg;
  arcturus.pm_ra_cosdec_rad_per_yr = -1093.45 * kRadPerMas;
  arcturus.pm_dec_rad_per_yr = -1999.40 * kRadPerMas;
  arcturus.parallax_rad = 88.85 * kRadPerMas;
  arcturus.radial_velocity_km_per_s = -5.2;
  const Instant t = Utc(2018, 4, 2, 0, 0, 0);  // J2018.25 to a few minutes
  const ApparentPlace ap(t, ObserverState{}, 1991.25);
  const ApparentPlace::Place p = ap.Of(arcturus);
  const Eigen::Vector3d u0 = UnitVectorFromRaDec(arcturus.astrometry_ra_rad, arcturus.astrometry_dec_rad);
  const double years = t.JulianEpochTdb() - 1991.25;
  const double mu = std::hypot(1093.45, 1999.40) * kRadPerMas;
  EXPECT_NEAR(AngleBetweenRad(p.barycentric, u0), mu * years, 5e-5 * mu * years);
  EXPECT_NEAR(AngleBetweenRad(p.barycentric, u0) / kRadPerArcsec, 61.53, 0.01);
  // Position angle of the motion: atan2(μα*, μδ) from north through east.
  const Eigen::Vector3d east(-std::sin(arcturus.astrometry_ra_rad), std::cos(arcturus.astrometry_ra_rad), 0);
  const Eigen::Vector3d north = u0.cross(east);
  const Eigen::Vector3d d = p.barycentric - u0;
  EXPECT_NEAR(std::atan2(d.dot(east), d.dot(north)), std::atan2(-1093.45, -1999.40), 1e-4);
  // Parallax from the geocentre: at most ϖ |e_b| ≈ 89 mas.
  EXPECT_LT(AngleBetweenRad(p.astrometric, p.barycentric), 88.85 * kRadPerMas * 1.03);  // |e_b| <= 1.017 + 0.01 au
  EXPECT_GT(AngleBetweenRad(p.astrometric, p.barycentric), 1 * kRadPerMas);
}

// ------------------------------------------------------------- rendering

TEST(ApparentPlace, RendererDrawsTheApparentPlace) {
  const Catalog catalog = LoadEmbeddedCatalog();
  const StarIndex index(catalog);
  const optics::Camera camera{optics::CameraParams{}};
  const optics::GaussianPsf psf({optics::BivariateNormal{1.2, 1.2, 0.0}, optics::BivariateNormal{1.2, 1.2, 0.0},
                                 optics::BivariateNormal{1.2, 1.2, 0.0}});
  const detector::DetectorModel detector(detector::DetectorParams{}.WithoutFixedPattern());
  const SkyRenderer renderer(catalog, index, camera, psf, detector);
  SkyScene scene;
  scene.attitude = Attitude::FromRaDecRoll(83.8 * kRadPerDeg, -1.0 * kRadPerDeg, 180 * kRadPerDeg);
  const auto catalog_stars = renderer.ProjectStars(scene, 0.0);
  CircularOrbit leo;
  leo.altitude_m = 550e3;
  scene.apparent_place.emplace(Utc(2025, 12, 21, 0, 0, 0), leo.StateAt(0), 2000.0);
  const auto apparent_stars = renderer.ProjectStars(scene, 0.0);
  ASSERT_GT(apparent_stars.size(), 300u);
  const Eigen::Matrix3d& R = scene.attitude.R_sensor_from_icrs();
  const double f_px = camera.focal_length_px();
  double max_shift_px = 0;
  for (const StarTruth& t : apparent_stars) {
    const Eigen::Vector3d u = R * scene.apparent_place->Apparent(catalog.stars[t.star_index]);
    EXPECT_NEAR(t.ideal_x_px, camera.principal_point_px().x() + f_px * u.x() / u.z(), 1e-9);
    EXPECT_NEAR(t.ideal_y_px, camera.principal_point_px().y() + f_px * u.y() / u.z(), 1e-9);
    for (const StarTruth& c : catalog_stars) {
      if (c.star_index == t.star_index) max_shift_px = std::max(max_shift_px, std::hypot(t.x_px - c.x_px, t.y_px - c.y_px));
    }
  }
  // ~20″ + 5″ at 37.8″/px (the default camera: 2.2 µm at 12 mm): up to ~0.7 px.
  EXPECT_GT(max_shift_px, 0.3);
  EXPECT_LT(max_shift_px, 27.0 * kRadPerArcsec * f_px * 1.3);
}

}  // namespace
}  // namespace starsim::sim
