// Cone searches on a star catalog (sim/star_index.h).
//
// StarIndex answers "which stars brighter than V_lim lie within angle r of
// direction c?" without looking at every star. The sphere is cut into the six
// faces of a cube, each face into a 32 x 32 grid of cells in gnomonic
// coordinates (s, t) = (u_minor1, u_minor2) / |u_major| in [-1, 1]^2, so cell
// edges are great circles. Every cell keeps its stars sorted by V magnitude,
// so a magnitude cut is a prefix of the list. On top of the cells sits a
// quadtree per face (1 x 1 ... 32 x 32); every node stores the unit vector of
// its centre, the angle to its farthest corner (a cell is a spherically
// convex quadrilateral, so a cap that holds its corners holds all of it) and
// the V magnitude of its brightest star. A query descends the trees,
// drops nodes that are too far or too faint, takes whole nodes that lie
// inside the cone, and tests single stars only in cells that straddle its
// edge. Node radii carry a 1e-9 rad margin so that rounding never drops a
// star: the result is exactly the brute-force set.
//
// The index copies what it needs (unit vectors, magnitudes), so it stays
// valid if the catalog is destroyed; indices refer to catalog.stars as it was
// at construction. Queries are const and safe to run from many threads.
//
// Example:
//   sim::StarIndex index(catalog);
//   for (int i : index.QueryCone(boresight_icrs, half_diagonal_rad, 6.5)) {
//     const sim::Star& star = catalog.stars[i];
//   }
#pragma once

#include <vector>

#include <Eigen/Core>

#include "sim/catalog.h"

namespace starsim::sim {

class StarIndex {
 public:
  explicit StarIndex(const Catalog& catalog);

  // Indices into catalog.stars, ascending, of every star with
  //   star.u_icrs.dot(center_icrs.normalized()) >= cos(radius_rad)
  // and star.v_mag <= v_mag_limit. center_icrs need not be normalised but
  // must be nonzero and finite; radius_rad must be >= 0 (pi or more selects
  // the whole sky); v_mag_limit may be +infinity but not NaN. Violations are
  // programmer errors (STARSIM_CHECK).
  std::vector<int> QueryCone(const Eigen::Vector3d& center_icrs, double radius_rad,
                             double v_mag_limit) const;

  // Number of stars indexed (catalog.stars.size() at construction).
  int size() const { return static_cast<int>(star_index_.size()); }

  static constexpr int kFaces = 6;
  static constexpr int kLevels = 6;  // quadtree levels 0..5: 1, 2, ..., 32 nodes a side
  static constexpr int kCellsPerSide = 1 << (kLevels - 1);

 private:
  struct Node {
    Eigen::Vector3d center_icrs;  // unit vector of the node's gnomonic centre
    double radius_rad = 0;        // angle to the farthest corner, plus margin
    double min_v_mag = 0;         // brightest star under the node; +inf if empty
  };

  // Cell (i, j) of a face at the finest level, and node (i, j) of a face at
  // a level; i numbers s, j numbers t.
  static int CellId(int face, int i, int j);
  static int NodeId(int level, int face, int i, int j);

  void Visit(int level, int face, int i, int j, const Eigen::Vector3d& center, double radius_rad,
             double cos_radius, double v_mag_limit, bool allow_whole, std::vector<int>* out) const;
  void AppendCell(int cell, double v_mag_limit, std::vector<int>* out) const;
  void AppendCellTested(int cell, const Eigen::Vector3d& center, double cos_radius,
                        double v_mag_limit, std::vector<int>* out) const;

  // Stars in cell order, each cell sorted by v_mag (then by index).
  std::vector<int> cell_begin_;  // kFaces * kCellsPerSide^2 + 1 offsets
  std::vector<int> star_index_;  // index into catalog.stars
  std::vector<double> v_mag_;
  std::vector<Eigen::Vector3d> u_icrs_;
  std::vector<Node> nodes_;  // all levels, see NodeId
};

}  // namespace starsim::sim
