// Named unit conversions (core/units.h): SI inside, degrees, arcseconds and
// milliarcseconds only at the edges (YAML, reports). One definition each, so
// every conversion in starsim rounds the same way.
#pragma once

#include <numbers>

namespace starsim {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
inline constexpr double kArcsecPerRad = 180.0 / std::numbers::pi * 3600.0;
inline constexpr double kRadPerArcsec = kRadPerDeg / 3600.0;
inline constexpr double kRadPerMas = kRadPerDeg / 3.6e6;
inline constexpr double kMasPerRad = kDegPerRad * 3.6e6;

constexpr double RadFromDeg(double deg) { return deg * kRadPerDeg; }
constexpr double DegFromRad(double rad) { return rad * kDegPerRad; }
constexpr double RadFromArcsec(double arcsec) { return arcsec * kRadPerArcsec; }
constexpr double ArcsecFromRad(double rad) { return rad * kArcsecPerRad; }
constexpr double RadFromMas(double mas) { return mas * kRadPerMas; }

}  // namespace starsim
