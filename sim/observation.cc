#include "sim/observation.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include <erfa.h>

#include "core/errors.h"

namespace starsim::sim {
namespace {

constexpr double kMjdZero = 2400000.5;
constexpr double kTtMinusTaiS = 32.184;
constexpr int kFirstYear = 1972, kLastYear = 2100;  // UTC with whole leap seconds; ERFA's table

// Fills TT and TDB from TAI, UTC from TAI.
Instant FromTai(double tai1, double tai2) {
  Instant t;
  t.tai_jd1 = tai1;
  t.tai_jd2 = tai2;
  // ERFA only fails these for years it cannot handle, which InstantFromUtc excluded.
  STARSIM_CHECK(eraTaiutc(tai1, tai2, &t.utc_jd1, &t.utc_jd2) >= 0);
  eraTaitt(tai1, tai2, &t.tt_jd1, &t.tt_jd2);
  // UT1 ≈ UTC (|UT1 − UTC| < 0.9 s) is plenty for the diurnal term of TDB − TT (µs).
  const double ut_fraction = std::fmod(t.utc_jd1 - 0.5 + t.utc_jd2, 1.0);
  const double tdb_minus_tt_s = eraDtdb(t.tt_jd1, t.tt_jd2, ut_fraction < 0 ? ut_fraction + 1 : ut_fraction, 0, 0, 0);
  t.tdb_jd1 = t.tt_jd1;
  t.tdb_jd2 = t.tt_jd2 + tdb_minus_tt_s / kSecondsPerDay;
  return t;
}

// Reads exactly `digits` decimal digits at s[*pos].
bool ReadDigits(std::string_view s, size_t* pos, int digits, int* out) {
  if (*pos + digits > s.size()) return false;
  int v = 0;
  for (int k = 0; k < digits; ++k) {
    const char c = s[*pos + k];
    if (c < '0' || c > '9') return false;
    v = 10 * v + (c - '0');
  }
  *pos += digits;
  *out = v;
  return true;
}

bool Expect(std::string_view s, size_t* pos, char c) {
  if (*pos >= s.size() || s[*pos] != c) return false;
  ++*pos;
  return true;
}

}  // namespace

std::string Instant::IsoUtc() const {
  int y, m, d, hmsf[4];
  STARSIM_CHECK(eraD2dtf("UTC", 6, utc_jd1, utc_jd2, &y, &m, &d, hmsf) >= 0);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%06dZ", y, m, d, hmsf[0], hmsf[1], hmsf[2], hmsf[3]);
  return buf;
}

double Instant::MjdUtc() const { return (utc_jd1 - kMjdZero) + utc_jd2; }
double Instant::MjdTt() const { return (tt_jd1 - kMjdZero) + tt_jd2; }
double Instant::MjdTdb() const { return (tdb_jd1 - kMjdZero) + tdb_jd2; }
double Instant::TtMinusUtcS() const {
  int y, m, d;
  double fd, tai_minus_utc_s;
  STARSIM_CHECK(eraJd2cal(utc_jd1, utc_jd2, &y, &m, &d, &fd) == 0);
  STARSIM_CHECK(eraDat(y, m, d, fd, &tai_minus_utc_s) >= 0);
  return kTtMinusTaiS + tai_minus_utc_s;
}

double Instant::JulianEpochTdb() const { return eraEpj(tdb_jd1, tdb_jd2); }

std::optional<Instant> InstantFromUtc(int year, int month, int day, int hour, int minute, double second) {
  if (year < kFirstYear || year > kLastYear || !std::isfinite(second)) return std::nullopt;
  double utc1, utc2;
  const int status = eraDtf2d("UTC", year, month, day, hour, minute, second, &utc1, &utc2);
  // < 0: bad field; bit 2: the time is after the end of the day (second ≥ 60, or ≥ 61 in a leap second).
  if (status < 0 || (status & 2)) return std::nullopt;
  double tai1, tai2;
  if (eraUtctai(utc1, utc2, &tai1, &tai2) < 0) return std::nullopt;
  Instant t = FromTai(tai1, tai2);
  // eraTaiutc of eraUtctai returns the same UTC to ~1e-11 s; keep the given one exactly.
  t.utc_jd1 = utc1;
  t.utc_jd2 = utc2;
  return t;
}

std::optional<Instant> ParseIsoUtc(std::string_view s, std::string* why) {
  auto fail = [&](const char* reason) -> std::optional<Instant> {
    if (why) *why = reason;
    return std::nullopt;
  };
  size_t pos = 0;
  int y, mo, d, h, mi, sec_int;
  if (!ReadDigits(s, &pos, 4, &y) || !Expect(s, &pos, '-') || !ReadDigits(s, &pos, 2, &mo) || !Expect(s, &pos, '-') ||
      !ReadDigits(s, &pos, 2, &d)) {
    return fail("not an ISO 8601 date YYYY-MM-DD");
  }
  if (!(Expect(s, &pos, 'T') || Expect(s, &pos, ' '))) return fail("the date is not followed by 'T' and a time");
  if (!ReadDigits(s, &pos, 2, &h) || !Expect(s, &pos, ':') || !ReadDigits(s, &pos, 2, &mi) || !Expect(s, &pos, ':') ||
      !ReadDigits(s, &pos, 2, &sec_int)) {
    return fail("not an ISO 8601 time hh:mm:ss");
  }
  double second = sec_int;
  if (pos < s.size() && s[pos] == '.') {
    const size_t start = pos;
    ++pos;
    while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') ++pos;
    if (pos == start + 1) return fail("no digits after the decimal point of the seconds");
    double fraction = 0;
    const std::string digits = "0" + std::string(s.substr(start, pos - start));
    std::from_chars(digits.data(), digits.data() + digits.size(), fraction);
    second += fraction;
  }
  if (pos < s.size() && s[pos] == 'Z') ++pos;
  if (pos != s.size()) return fail("unexpected text after the time (only a final 'Z' is allowed: UTC)");
  if (y < kFirstYear || y > kLastYear) return fail("year outside 1972..2100");
  const std::optional<Instant> t = InstantFromUtc(y, mo, d, h, mi, second);
  if (!t) return fail("no such UTC date and time (month 1-12, day of that month, hour 0-23, minute 0-59, second < 60 or < 61 in a leap second)");
  return t;
}

Instant AddSeconds(const Instant& t, double dt_s) {
  if (dt_s == 0.0) return t;
  return FromTai(t.tai_jd1, t.tai_jd2 + dt_s / kSecondsPerDay);
}

double CircularOrbit::MeanMotionRadPerS() const {
  const double r = RadiusM();
  return std::sqrt(kEarthGmM3PerS2 / (r * r * r));
}

double CircularOrbit::SpeedMPerS() const { return std::sqrt(kEarthGmM3PerS2 / RadiusM()); }

ObserverState CircularOrbit::StateAt(double dt_s) const {
  const double r = RadiusM(), n = MeanMotionRadPerS();
  const double u = argument_of_latitude_rad + n * dt_s;
  const double cu = std::cos(u), su = std::sin(u);
  const double co = std::cos(raan_rad), so = std::sin(raan_rad);
  const double ci = std::cos(inclination_rad), si = std::sin(inclination_rad);
  ObserverState s;
  s.position_gcrs_m = r * Eigen::Vector3d(co * cu - so * su * ci, so * cu + co * su * ci, su * si);
  s.velocity_gcrs_m_per_s = r * n * Eigen::Vector3d(-co * su - so * cu * ci, -so * su + co * cu * ci, cu * si);
  return s;
}

ObserverState Observer::StateAt(double dt_s) const {
  switch (model) {
    case Model::kGeocentre:
      return {};
    case Model::kGcrsState:
      return state;
    case Model::kCircularOrbit:
      return orbit.StateAt(dt_s);
  }
  return {};
}

std::string_view ObserverModelName(Observer::Model model) {
  switch (model) {
    case Observer::Model::kGeocentre:
      return "geocentre";
    case Observer::Model::kGcrsState:
      return "gcrs_state";
    case Observer::Model::kCircularOrbit:
      return "circular_orbit";
  }
  return "unknown";
}

}  // namespace starsim::sim
