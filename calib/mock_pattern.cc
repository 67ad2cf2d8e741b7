#include "calib/mock_pattern.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "core/errors.h"

namespace starsim::calib {

double ArcLengthRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

double DihedralAngleRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return ArcLengthRad(a.cross(b), a.cross(c));
}

TripleMetrics MeasureTriple(const Triple& t) {
  TripleMetrics m;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& a = t[i];
    const Eigen::Vector3d& b = t[(i + 1) % 3];
    const Eigen::Vector3d& c = t[(i + 2) % 3];
    m.arc_rad[i] = ArcLengthRad(a, b);
    m.dihedral_rad[i] = DihedralAngleRad(a, b, c);
  }
  return m;
}

MockPatternStats CompareTriples(const std::vector<Triple>& measured, const std::vector<Triple>& truth) {
  if (measured.empty() || measured.size() != truth.size()) {
    throw InputError("mock pattern", "triples", "measured and true lists must be non-empty and equally long",
                     std::to_string(measured.size()) + " vs " + std::to_string(truth.size()), "equal, >= 1");
  }
  MockPatternStats s;
  s.triples = static_cast<int>(measured.size());
  for (size_t k = 0; k < measured.size(); ++k) {
    const TripleMetrics m = MeasureTriple(measured[k]), t = MeasureTriple(truth[k]);
    for (int i = 0; i < 3; ++i) {
      const double da = std::fabs(m.arc_rad[i] - t.arc_rad[i]);
      const double dd = std::fabs(m.dihedral_rad[i] - t.dihedral_rad[i]);
      s.arc_mean_rad += da, s.dihedral_mean_rad += dd;
      s.arc_max_rad = std::max(s.arc_max_rad, da);
      s.dihedral_max_rad = std::max(s.dihedral_max_rad, dd);
    }
  }
  s.arc_mean_rad /= 3.0 * s.triples;
  s.dihedral_mean_rad /= 3.0 * s.triples;
  return s;
}

std::vector<Triple> RotatingTrianglePattern(double radius_rad, int count) {
  if (!(radius_rad > 0 && radius_rad < M_PI / 2) || count < 1) {
    throw InputError("mock pattern", "radius_rad/count", "out of range",
                     FormatValue(radius_rad) + ", " + std::to_string(count), "(0, pi/2), >= 1");
  }
  std::vector<Triple> out;
  for (int k = 0; k < count; ++k) {
    Triple t;
    for (int i = 0; i < 3; ++i) {
      const double az = 2 * M_PI * k / count + 2 * M_PI * i / 3.0;
      t[i] = Eigen::Vector3d(std::sin(radius_rad) * std::cos(az), std::sin(radius_rad) * std::sin(az),
                             std::cos(radius_rad));
    }
    out.push_back(t);
  }
  return out;
}

}  // namespace starsim::calib
