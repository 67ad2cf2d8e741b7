#include "sim/star_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include <Eigen/Geometry>

#include "core/errors.h"

namespace starsim::sim {
namespace {

constexpr double kPi = std::numbers::pi;
// Added to every node radius so that rounding in angles (~1e-16 rad) never
// drops a star from a node it belongs to.
constexpr double kMarginRad = 1e-9;
// Whole nodes are taken without testing single stars only for cone radii r
// at least this far from 0 and pi, where the margin is far above the rounding
// of u.dot(c): cos(r - 1e-9) - cos(r) >= 1e-9 sin(r) >= 1e-13 > 1e-16.
constexpr double kMinWholeNodeRadiusRad = 1e-4;

// Face of the cube a direction falls on: axis of the largest |component|
// and its sign, numbered 2 * axis + (negative ? 1 : 0).
struct FacePoint {
  int face;
  double s, t;  // gnomonic coordinates in [-1, 1]
};

FacePoint ToFace(const Eigen::Vector3d& u) {
  const Eigen::Vector3d a = u.cwiseAbs();
  int axis = 0;
  if (a.y() > a[axis]) axis = 1;
  if (a.z() > a[axis]) axis = 2;
  const double major = a[axis];
  const bool negative = u[axis] < 0;
  return {2 * axis + (negative ? 1 : 0), u[(axis + 1) % 3] / major, u[(axis + 2) % 3] / major};
}

// Unit vector at gnomonic (s, t) on a face (the inverse of ToFace).
Eigen::Vector3d FromFace(int face, double s, double t) {
  const int axis = face / 2;
  Eigen::Vector3d v;
  v[axis] = (face % 2 == 1) ? -1.0 : 1.0;
  v[(axis + 1) % 3] = s;
  v[(axis + 2) % 3] = t;
  return v.normalized();
}

int GridIndex(double s, int side) {
  const int i = static_cast<int>(std::floor((s + 1.0) * 0.5 * side));
  return std::clamp(i, 0, side - 1);
}

// Angle between two unit vectors, accurate at all angles.
double AngleRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

int NodesBefore(int level) {
  int count = 0;
  for (int l = 0; l < level; ++l) count += StarIndex::kFaces << (2 * l);
  return count;
}

}  // namespace

int StarIndex::CellId(int face, int i, int j) {
  return (face * kCellsPerSide + i) * kCellsPerSide + j;
}

int StarIndex::NodeId(int level, int face, int i, int j) {
  const int side = 1 << level;
  return NodesBefore(level) + (face * side + i) * side + j;
}

StarIndex::StarIndex(const Catalog& catalog) {
  STARSIM_CHECK_LE(catalog.stars.size(), static_cast<size_t>(std::numeric_limits<int>::max()));
  const int n = static_cast<int>(catalog.stars.size());
  constexpr int kCells = kFaces * kCellsPerSide * kCellsPerSide;

  // Bucket the stars by cell, then sort each cell by magnitude.
  std::vector<int> cell_of(n);
  cell_begin_.assign(kCells + 1, 0);
  for (int k = 0; k < n; ++k) {
    const FacePoint p = ToFace(catalog.stars[k].u_icrs);
    cell_of[k] = CellId(p.face, GridIndex(p.s, kCellsPerSide), GridIndex(p.t, kCellsPerSide));
    ++cell_begin_[cell_of[k] + 1];
  }
  std::partial_sum(cell_begin_.begin(), cell_begin_.end(), cell_begin_.begin());
  star_index_.resize(n);
  std::vector<int> fill(cell_begin_.begin(), cell_begin_.end() - 1);
  for (int k = 0; k < n; ++k) star_index_[fill[cell_of[k]]++] = k;
  for (int c = 0; c < kCells; ++c) {
    std::sort(star_index_.begin() + cell_begin_[c], star_index_.begin() + cell_begin_[c + 1],
              [&](int a, int b) {
                const double va = catalog.stars[a].v_mag, vb = catalog.stars[b].v_mag;
                return va < vb || (va == vb && a < b);
              });
  }
  v_mag_.resize(n);
  u_icrs_.resize(n);
  for (int k = 0; k < n; ++k) {
    v_mag_[k] = catalog.stars[star_index_[k]].v_mag;
    u_icrs_[k] = catalog.stars[star_index_[k]].u_icrs;
  }

  // Quadtree nodes: geometry from the gnomonic square, min V from the cells.
  nodes_.resize(NodesBefore(kLevels));
  for (int level = kLevels - 1; level >= 0; --level) {
    const int side = 1 << level;
    const double step = 2.0 / side;
    for (int face = 0; face < kFaces; ++face) {
      for (int i = 0; i < side; ++i) {
        for (int j = 0; j < side; ++j) {
          Node& node = nodes_[NodeId(level, face, i, j)];
          const double s0 = -1.0 + i * step, t0 = -1.0 + j * step;
          node.center_icrs = FromFace(face, s0 + 0.5 * step, t0 + 0.5 * step);
          double radius = 0;
          for (int corner = 0; corner < 4; ++corner) {
            const Eigen::Vector3d v =
                FromFace(face, s0 + (corner & 1) * step, t0 + (corner >> 1) * step);
            radius = std::max(radius, AngleRad(node.center_icrs, v));
          }
          node.radius_rad = radius + kMarginRad;
          double min_v = std::numeric_limits<double>::infinity();
          if (level == kLevels - 1) {
            const int cell = CellId(face, i, j);
            if (cell_begin_[cell] < cell_begin_[cell + 1]) min_v = v_mag_[cell_begin_[cell]];
          } else {
            for (int child = 0; child < 4; ++child) {
              min_v = std::min(
                  min_v, nodes_[NodeId(level + 1, face, 2 * i + (child & 1), 2 * j + (child >> 1))]
                             .min_v_mag);
            }
          }
          node.min_v_mag = min_v;
        }
      }
    }
  }
}

std::vector<int> StarIndex::QueryCone(const Eigen::Vector3d& center_icrs, double radius_rad,
                                      double v_mag_limit) const {
  STARSIM_CHECK(center_icrs.allFinite());
  STARSIM_CHECK(center_icrs.norm() > 0);
  STARSIM_CHECK(radius_rad >= 0);  // also rejects NaN
  STARSIM_CHECK(!std::isnan(v_mag_limit));
  const Eigen::Vector3d center = center_icrs.normalized();
  const double radius = std::min(radius_rad, kPi);
  // At radius pi every direction qualifies, whatever the rounding of the dot.
  const double cos_radius =
      radius >= kPi ? -std::numeric_limits<double>::infinity() : std::cos(radius);
  // Near 0 and pi, cos is flat and the margin would no longer cover rounding.
  const bool allow_whole =
      radius >= kPi || (radius >= kMinWholeNodeRadiusRad && radius <= kPi - kMinWholeNodeRadiusRad);
  std::vector<int> out;
  for (int face = 0; face < kFaces; ++face) {
    Visit(0, face, 0, 0, center, radius, cos_radius, v_mag_limit, allow_whole, &out);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void StarIndex::Visit(int level, int face, int i, int j, const Eigen::Vector3d& center,
                      double radius_rad, double cos_radius, double v_mag_limit, bool allow_whole,
                      std::vector<int>* out) const {
  const Node& node = nodes_[NodeId(level, face, i, j)];
  if (node.min_v_mag > v_mag_limit) return;
  const double distance_rad = AngleRad(center, node.center_icrs);
  if (distance_rad > radius_rad + node.radius_rad) return;
  const bool whole = allow_whole && distance_rad + node.radius_rad <= radius_rad;
  const int shift = kLevels - 1 - level;
  if (whole || shift == 0) {
    // Every cell under the node; whole nodes need no per-star test.
    const int cells = 1 << shift;
    for (int ci = i << shift; ci < (i << shift) + cells; ++ci) {
      for (int cj = j << shift; cj < (j << shift) + cells; ++cj) {
        const int cell = CellId(face, ci, cj);
        if (whole) {
          AppendCell(cell, v_mag_limit, out);
        } else {
          AppendCellTested(cell, center, cos_radius, v_mag_limit, out);
        }
      }
    }
    return;
  }
  for (int child = 0; child < 4; ++child) {
    Visit(level + 1, face, 2 * i + (child & 1), 2 * j + (child >> 1), center, radius_rad,
          cos_radius, v_mag_limit, allow_whole, out);
  }
}

void StarIndex::AppendCell(int cell, double v_mag_limit, std::vector<int>* out) const {
  const auto begin = v_mag_.begin() + cell_begin_[cell];
  const auto end = std::upper_bound(begin, v_mag_.begin() + cell_begin_[cell + 1], v_mag_limit);
  for (auto it = begin; it != end; ++it) out->push_back(star_index_[it - v_mag_.begin()]);
}

void StarIndex::AppendCellTested(int cell, const Eigen::Vector3d& center, double cos_radius,
                                 double v_mag_limit, std::vector<int>* out) const {
  for (int k = cell_begin_[cell]; k < cell_begin_[cell + 1]; ++k) {
    if (v_mag_[k] > v_mag_limit) break;  // sorted: the rest are fainter
    if (u_icrs_[k].dot(center) >= cos_radius) out->push_back(star_index_[k]);
  }
}

}  // namespace starsim::sim
