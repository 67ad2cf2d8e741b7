#include "scenarios/observation_section.h"

#include <cmath>
#include <string>

#include "core/units.h"
#include "core/errors.h"
#include "scenarios/scenario.h"
#include "sim/attitude.h"

namespace starsim::scenarios {
namespace {
constexpr double kCKmPerS = sim::kSpeedOfLightMPerS / 1e3;
// The Earth's barycentric speed stays below 30.3 km/s; an observer's GCRS
// speed below c − 50 km/s keeps the sum below c.
constexpr double kMaxObserverSpeedKmPerS = kCKmPerS - 50.0;
constexpr double kMaxFrameIntervalS = 86400.0 * 366.0;
constexpr double kMaxObserverDistanceKm = 1.5e7;

sim::Observer ParseObserver(Section o) {
  sim::Observer obs;
  const std::string model = o.Choice("model", "geocentre", {"geocentre", "gcrs_state", "circular_orbit"});
  if (model == "geocentre") {
    o.RejectUnknown({"model"});
    return obs;
  }
  if (model == "gcrs_state") {
    obs.model = sim::Observer::Model::kGcrsState;
    if (!o.Has("position_km") || !o.Has("velocity_km_s")) {
      throw InputError(o.file(), o.path(), "gcrs_state needs position_km and velocity_km_s", "",
                       "position_km: [x, y, z], velocity_km_s: [vx, vy, vz] (GCRS)");
    }
    // Within 0.1 au of the Earth (40 lunar distances, 10 x L2): the Sun stays ~1 au away.
    const auto r = o.NumberList("position_km", 3, -kMaxObserverDistanceKm, kMaxObserverDistanceKm);
    if (Eigen::Vector3d(r[0], r[1], r[2]).norm() > kMaxObserverDistanceKm) {
      throw InputError(o.file(), o.path() + ".position_km", "too far from the Earth",
                       FormatValue(Eigen::Vector3d(r[0], r[1], r[2]).norm()) + " km (distance)",
                       "distance <= 1.5e7 km (0.1 au)");
    }
    // Wide component bounds: the speed check below names a faster-than-light velocity as such.
    const auto v = o.NumberList("velocity_km_s", 3, -1e7, 1e7);
    obs.state.position_gcrs_m = 1e3 * Eigen::Vector3d(r[0], r[1], r[2]);
    const Eigen::Vector3d v_km_s(v[0], v[1], v[2]);
    if (!(v_km_s.norm() < kMaxObserverSpeedKmPerS)) {
      throw InputError(o.file(), o.path() + ".velocity_km_s",
                       v_km_s.norm() >= kCKmPerS ? "faster than light" : "too close to the speed of light",
                       FormatValue(v_km_s.norm()) + " km/s (speed)",
                       "speed < " + FormatValue(kMaxObserverSpeedKmPerS) +
                           " km/s (c - 50 km/s: with the Earth's 30 km/s the barycentric speed stays below c)");
    }
    obs.state.velocity_gcrs_m_per_s = 1e3 * v_km_s;
    o.RejectUnknown({"model", "position_km", "velocity_km_s"});
    return obs;
  }
  obs.model = sim::Observer::Model::kCircularOrbit;
  if (!o.Has("altitude_km")) {
    throw InputError(o.file(), o.path() + ".altitude_km", "circular_orbit needs altitude_km", "", "[100, 1000000] km");
  }
  obs.orbit.altitude_m = 1e3 * o.Number("altitude_km", 550.0, 100.0, 1e6);
  obs.orbit.inclination_rad = kRadPerDeg * o.Number("inclination_deg", 0.0, 0.0, 180.0);
  obs.orbit.raan_rad = kRadPerDeg * o.Number("raan_deg", 0.0, 0.0, 360.0);
  obs.orbit.argument_of_latitude_rad = kRadPerDeg * o.Number("argument_of_latitude_deg", 0.0, 0.0, 360.0);
  o.RejectUnknown({"model", "altitude_km", "inclination_deg", "raan_deg", "argument_of_latitude_deg"});
  return obs;
}

Eigen::Vector3d RaDecDeg(const Eigen::Vector3d& u) {
  double ra, dec;
  sim::RaDecFromUnitVector(u, &ra, &dec);
  return {ra * kDegPerRad, dec * kDegPerRad, 0.0};
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::optional<sim::Observation> ParseObservation(Section& top, int frames) {
  if (!top.Has("observation")) {
    for (const char* key : {"observer", "apparent_place"}) {
      if (top.Has(key)) {
        throw InputError(top.file(), key, "needs an observation time", "", "observation.utc set as well");
      }
    }
    return std::nullopt;
  }
  Section s = top.Child("observation");
  sim::Observation obs;
  const std::string utc = s.String("utc", "");
  if (utc.empty()) {
    throw InputError(s.file(), "observation.utc", "missing", "", "ISO 8601 UTC, e.g. 2025-03-20T12:00:00Z");
  }
  std::string why;
  const std::optional<sim::Instant> t0 = sim::ParseIsoUtc(utc, &why);
  if (!t0) {
    throw InputError(s.file(), "observation.utc", why, utc,
                     "ISO 8601 UTC YYYY-MM-DDThh:mm:ss[.s][Z], a real date and time in 1972..2100");
  }
  obs.t0 = *t0;
  obs.frame_interval_s = s.Number("frame_interval_s", 0.0, 0.0, kMaxFrameIntervalS);
  s.RejectUnknown({"utc", "frame_interval_s"});
  // 130 years bounds the span before any calendar arithmetic on it.
  const double span_s = obs.FrameOffsetS(static_cast<uint64_t>(frames - 1));
  if (span_s > 130 * 365.25 * 86400.0 || std::stoi(obs.FrameTime(static_cast<uint64_t>(frames - 1)).IsoUtc().substr(0, 4)) > 2100) {
    throw InputError(s.file(), "observation.frame_interval_s", "the last frame falls after 2100",
                     FormatValue(obs.frame_interval_s) + " s x " + std::to_string(frames - 1) + " frames",
                     "t0 + (frames - 1) x frame_interval_s before 2101");
  }
  obs.observer = ParseObserver(top.Child("observer"));
  obs.apparent_place = top.Choice("apparent_place", "true", {"true", "false"}) == "true";
  return obs;
}

std::optional<sim::ApparentPlace> FrameApparentPlace(const SkyScenario& sc, const sim::Catalog& catalog,
                                                     uint64_t frame) {
  if (!sc.observation) return std::nullopt;
  return sim::ApparentPlace(sc.observation->FrameTime(frame), sc.observation->ObserverAt(frame),
                            catalog.astrometry_epoch_jyear);
}

void ApplyObservation(const SkyScenario& sc, const sim::Catalog& catalog, uint64_t frame, sim::SkyScene* scene) {
  if (!sc.observation || !sc.observation->apparent_place) return;
  scene->apparent_place = FrameApparentPlace(sc, catalog, frame);
}

std::string FrameStartUtc(const SkyScenario& sc, uint64_t frame) {
  if (!sc.observation) return "";
  // The reference time is the middle of the first row's exposure.
  return sim::AddSeconds(sc.observation->FrameTime(frame), -0.5 * sc.exposure_s).IsoUtc();
}

nlohmann::json ObservationTruthJson(const SkyScenario& sc, const sim::ApparentPlace& place,
                                    const sim::Catalog& catalog, const sim::Attitude& attitude) {
  const sim::Observation& o = *sc.observation;
  const sim::Instant& t = place.instant();
  const sim::ObserverState& s = place.observer();
  nlohmann::json observer = {{"model", sim::ObserverModelName(o.observer.model)},
                             {"position_gcrs_m", Vec(s.position_gcrs_m)},
                             {"velocity_gcrs_m_per_s", Vec(s.velocity_gcrs_m_per_s)}};
  if (o.observer.model == sim::Observer::Model::kCircularOrbit) {
    const sim::CircularOrbit& orb = o.observer.orbit;
    observer["orbit"] = {{"altitude_m", orb.altitude_m}, {"radius_m", orb.RadiusM()},
                         {"inclination_deg", orb.inclination_rad * kDegPerRad}, {"raan_deg", orb.raan_rad * kDegPerRad},
                         {"argument_of_latitude_at_t0_deg", orb.argument_of_latitude_rad * kDegPerRad},
                         {"speed_m_per_s", orb.SpeedMPerS()},
                         {"model", "circular Kepler orbit, point-mass Earth GM 3.986004418e14 m3/s2, R_E 6378137 m"}};
  }
  const Eigen::Vector3d b = attitude.boresight_icrs();
  const Eigen::Vector3d b_catalog = place.DirectionSeenAt(b);
  const Eigen::Vector3d b_app = RaDecDeg(b), b_cat = RaDecDeg(b_catalog);
  return {
      {"utc", t.IsoUtc()},
      {"exposure_start_utc", sim::AddSeconds(t, -0.5 * sc.exposure_s).IsoUtc()},
      {"time_reference", "utc, mjd_*: the middle of the first row's exposure (the attitude's reference time)"},
      {"mjd_utc", t.MjdUtc()}, {"mjd_tt", t.MjdTt()}, {"mjd_tdb", t.MjdTdb()},
      {"tt_minus_utc_s", t.TtMinusUtcS()},
      {"julian_epoch_tdb", t.JulianEpochTdb()},
      {"frame_interval_s", o.frame_interval_s},
      {"observer", observer},
      {"earth_barycentric_velocity_m_per_s", Vec(place.earth_barycentric_velocity_m_per_s())},
      {"observer_barycentric_velocity_m_per_s", Vec(place.observer_barycentric_velocity_c() * sim::kSpeedOfLightMPerS)},
      {"observer_barycentric_position_au", Vec(place.observer_barycentric_position_au())},
      {"place_drawn", o.apparent_place ? "apparent" : "catalog"},
      {"apparent_place", "space motion to the epoch (eraPmsafe), parallax, deflection by the Sun (eraLd), "
                         "aberration with the Earth's (eraEpv00) plus the observer's velocity (eraAb): GCRS proper "
                         "direction (sim/apparent_place.h)"},
      {"attitude_frame", "GCRS axes = ICRS axes: q_sensor_from_icrs maps the drawn directions to the sensor"},
      {"catalog", {{"astrometry_epoch_jyear", catalog.astrometry_epoch_jyear}, {"space_motion", catalog.space_motion},
                   {"position_precision_arcsec", catalog.position_precision_arcsec}}},
      {"boresight", {{"apparent_ra_deg", b_app.x()}, {"apparent_dec_deg", b_app.y()},
                     {"catalog_ra_deg", b_cat.x()}, {"catalog_dec_deg", b_cat.y()},
                     {"apparent_minus_catalog_arcsec", sim::AngleBetweenRad(b, b_catalog) * kArcsecPerRad},
                     {"meaning", "catalog_*: the ICRS direction (no space motion) seen at the boresight; a solver "
                                 "that matches catalog places finds this boresight"}}},
  };
}

std::vector<detector::FitsCard> ObservationFitsCards(const SkyScenario& sc, const sim::ApparentPlace& place) {
  const sim::Instant& t = place.instant();
  const sim::Instant start = sim::AddSeconds(t, -0.5 * sc.exposure_s);
  const sim::ObserverState& s = place.observer();
  std::string avg = t.IsoUtc();
  avg.pop_back();  // FITS dates carry no 'Z'
  std::vector<detector::FitsCard> cards = {
      {"TIMESYS", std::string("UTC"), "time scale of DATE-OBS, MJD-OBS, DATE-AVG, MJD-AVG"},
      {"MJD-OBS", start.MjdUtc(), "[d] exposure start (first row), MJD UTC"},
      {"DATE-AVG", avg, "[UTC] reference time: middle of the first row's exposure"},
      {"MJD-AVG", t.MjdUtc(), "[d] reference time, MJD UTC"},
      {"MJD-TT", t.MjdTt(), "[d] reference time, MJD TT"},
      {"OBSGCRSX", s.position_gcrs_m.x(), "[m] observer GCRS position x"},
      {"OBSGCRSY", s.position_gcrs_m.y(), "[m] observer GCRS position y"},
      {"OBSGCRSZ", s.position_gcrs_m.z(), "[m] observer GCRS position z"},
      {"OBSGCRVX", s.velocity_gcrs_m_per_s.x(), "[m/s] observer GCRS velocity x"},
      {"OBSGCRVY", s.velocity_gcrs_m_per_s.y(), "[m/s] observer GCRS velocity y"},
      {"OBSGCRVZ", s.velocity_gcrs_m_per_s.z(), "[m/s] observer GCRS velocity z"},
  };
  if (sc.observation->apparent_place) {
    cards.push_back({"COMMENT", std::string("WCS maps pixels to APPARENT directions: GCRS proper directions of this"), ""});
    cards.push_back({"COMMENT", std::string("observer at DATE-AVG (aberration, light deflection, proper motion and"), ""});
    cards.push_back({"COMMENT", std::string("parallax applied); RADESYS ICRS names the axes (GCRS axes = ICRS axes)."), ""});
  } else {
    cards.push_back({"COMMENT", std::string("WCS maps pixels to catalog places (ICRS; no aberration applied)."), ""});
  }
  return cards;
}

}  // namespace starsim::scenarios
