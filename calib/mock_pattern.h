// Mock star patterns: arc lengths and dihedral angles of star triples
// (calib/mock_pattern.h, Dzamba 2009 section 2.4.2).
//
// The thesis projects an equilateral triangle of three stars, rotated about
// the sensor boresight in 100 steps, images and centroids each star, and
// compares the arc lengths (angles between the star vectors) and dihedral
// angles (at each vertex, the angle between the great circles to the other
// two stars) with the generated pattern (Table 2.4).
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

namespace starsim::calib {

using Triple = std::array<Eigen::Vector3d, 3>;

// Angle between two directions, atan2(|a × b|, a · b) (exact near 0 and π).
double ArcLengthRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// At vertex a: the angle between the planes (a, b) and (a, c).
double DihedralAngleRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

struct TripleMetrics {
  std::array<double, 3> arc_rad{};       // |ab|, |bc|, |ca|
  std::array<double, 3> dihedral_rad{};  // at a, b, c
};
TripleMetrics MeasureTriple(const Triple& t);

struct MockPatternStats {
  int triples = 0;
  double arc_mean_rad = 0, arc_max_rad = 0;            // of |measured − true|
  double dihedral_mean_rad = 0, dihedral_max_rad = 0;
};
// Throws InputError when the two lists differ in length or are empty.
MockPatternStats CompareTriples(const std::vector<Triple>& measured, const std::vector<Triple>& truth);

// The thesis pattern in the sensor frame: three stars 120° apart on a circle
// of off-axis angle radius_rad about the boresight, rotated by 2π k / count
// for k = 0 .. count − 1.
std::vector<Triple> RotatingTrianglePattern(double radius_rad, int count);

}  // namespace starsim::calib
