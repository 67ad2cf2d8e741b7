// Observation time and observer motion (sim/observation.h).
//
// An Instant holds one moment in the time scales the apparent place needs,
// each as an ERFA two-part Julian date (jd1 + jd2): UTC (ERFA's quasi-JD,
// with leap seconds), TAI, TT = TAI + 32.184 s and TDB = TT + (TDB − TT)
// from eraDtdb at the geocentre (its ±1.7 ms periodic term; the ~2 µs
// topocentric terms are left out). UTC → TAI uses ERFA's leap-second table
// (liberfa 2.0.0: last leap second 2017-01-01, TAI − UTC = 37 s, held
// constant for later dates, for which ERFA flags the year "dubious").
//
// Frame k of a scenario is at t0 + k·Δt in uniform (TAI) seconds, so a run
// across a leap second keeps its cadence.
//
// The observer's state is in the GCRS (geocentric, ICRS axes), metres and
// m/s: the geocentre (zero), an explicit state held fixed for every frame, or
// a circular Keplerian orbit of radius R_E + altitude about a point-mass
// Earth (GM = 3.986004418e14 m³/s², R_E = 6 378 137 m, WGS 84) with
// inclination i, right ascension of the ascending node Ω and argument of
// latitude u0 at t0, all referred to the GCRS equator and x axis (the J2000
// mean equator and equinox to 0.02″; not the true equator of date):
//     u(t) = u0 + n (t − t0),  n = sqrt(GM / r³),
//     r(t) = r (cos Ω cos u − sin Ω sin u cos i,
//               sin Ω cos u + cos Ω sin u cos i,  sin u sin i),
//     v(t) = r n (−cos Ω sin u − sin Ω cos u cos i,
//                 −sin Ω sin u + cos Ω cos u cos i,  cos u sin i).
// The orbit is a model, not an ephemeris: J2 and drag are ignored (J2 turns
// the node of an equatorial 550-km orbit by 0.5° per revolution). The truth
// records the state used, so a frame and its truth agree whatever the model.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace starsim::sim {

inline constexpr double kEarthGmM3PerS2 = 3.986004418e14;      // WGS 84 / EGM96
inline constexpr double kEarthEquatorialRadiusM = 6378137.0;   // WGS 84
inline constexpr double kSpeedOfLightMPerS = 299792458.0;
inline constexpr double kSecondsPerDay = 86400.0;

struct Instant {
  double utc_jd1 = 0, utc_jd2 = 0;  // ERFA quasi-JD UTC
  double tai_jd1 = 0, tai_jd2 = 0;
  double tt_jd1 = 0, tt_jd2 = 0;
  double tdb_jd1 = 0, tdb_jd2 = 0;

  // "YYYY-MM-DDThh:mm:ss.ssssssZ" (UTC, microseconds, 60 in a leap second).
  std::string IsoUtc() const;
  // Modified Julian dates (JD − 2400000.5), for FITS MJD-OBS and the truth.
  double MjdUtc() const;
  double MjdTt() const;
  double MjdTdb() const;
  // TT − UTC in seconds: 32.184 s + TAI − UTC (ERFA's leap-second table).
  // (Differences of the quasi-JDs are not seconds on a day with a leap second.)
  double TtMinusUtcS() const;
  // Julian epoch (J2000.0 + (TDB − 2000-01-01T12 TDB) / 365.25 d).
  double JulianEpochTdb() const;
};

// The instant of a UTC calendar time; std::nullopt when ERFA rejects the
// date or time (bad month, day, hour, minute, second beyond the day's end)
// or the year is outside 1972..2100 (UTC with whole leap seconds).
std::optional<Instant> InstantFromUtc(int year, int month, int day, int hour, int minute, double second);

// Parses ISO 8601 UTC "YYYY-MM-DDThh:mm:ss[.fraction][Z]" (a space may stand
// for the T). On failure returns std::nullopt and, when why is not null,
// says what is wrong.
std::optional<Instant> ParseIsoUtc(std::string_view text, std::string* why);

// The instant dt_s uniform (TAI) seconds after t.
Instant AddSeconds(const Instant& t, double dt_s);

// Position and velocity of the observer in the GCRS.
struct ObserverState {
  Eigen::Vector3d position_gcrs_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_gcrs_m_per_s = Eigen::Vector3d::Zero();
};

struct CircularOrbit {
  double altitude_m = 550e3;
  double inclination_rad = 0, raan_rad = 0, argument_of_latitude_rad = 0;  // at t0

  double RadiusM() const { return kEarthEquatorialRadiusM + altitude_m; }
  double MeanMotionRadPerS() const;
  double SpeedMPerS() const;  // r n = sqrt(GM / r)
  ObserverState StateAt(double dt_s) const;  // dt_s after t0
};

struct Observer {
  enum class Model { kGeocentre, kGcrsState, kCircularOrbit };
  Model model = Model::kGeocentre;
  ObserverState state;  // kGcrsState
  CircularOrbit orbit;  // kCircularOrbit

  ObserverState StateAt(double dt_s) const;
};

std::string_view ObserverModelName(Observer::Model model);  // "geocentre", "gcrs_state", "circular_orbit"

// The scenario's `observation:`, `observer:` and `apparent_place:` keys.
struct Observation {
  Instant t0;                   // the first frame's reference time
  double frame_interval_s = 0;  // frame k at t0 + k·frame_interval_s
  Observer observer;
  bool apparent_place = true;   // draw the apparent place (else the catalog place)

  double FrameOffsetS(uint64_t frame) const { return static_cast<double>(frame) * frame_interval_s; }
  Instant FrameTime(uint64_t frame) const { return AddSeconds(t0, FrameOffsetS(frame)); }
  ObserverState ObserverAt(uint64_t frame) const { return observer.StateAt(FrameOffsetS(frame)); }
};

}  // namespace starsim::sim
