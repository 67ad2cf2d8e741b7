// Star-identification pattern database (calib/star_id_database.h).
//
// Method: 4-star edge-ratio hashing after Tetra (Brown & Stubis 2017, "TETRA:
// Star identification with hash tables", AIAA/USU SmallSat SSC17-X-11) and its
// open implementation tetra3 (Pettersson, ESA, 2021; cedar-solve). A pattern
// is four stars; its six pairwise angles sorted e0 <= ... <= e5 give five
// ratios r_i = e_i / e5 in (0, 1], which do not change with the attitude nor
// (to first order) with the focal length, so a 1 % focal-length error leaves
// the key intact. Each ratio is cut into bins of ratio_bin_width; the five bin
// numbers form the key, hashed into a bucket table. A lookup with a tolerance
// ratio_tolerance visits every bin combination the tolerance box touches
// (at most 2^5 = 32 keys, since the bin width is >= 2 x the tolerance).
//
// Which stars (docs/star_id.md):
//  * verification stars: every catalog star with V <= verify_mag_limit, less
//    the fainter member of any pair closer than double_star_separation_rad
//    (a detector sees such a pair as one blended centroid);
//  * pattern stars: the verification stars with V <= pattern_mag_limit that
//    have no neighbour of any magnitude within pattern_isolation_rad, thinned
//    brightest first so that no two lie closer than pattern_separation_rad
//    (tetra3's "pattern stars per FOV": a separation of s keeps about
//    (FOV/s)^2 pattern stars in a field);
//  * patterns: every 4-subset of pattern stars whose six angles are all
//    <= max_edge_rad (default: the short side of the camera's field, so a
//    pattern can lie in one frame at any roll).
//
// File format (version kStarIdDatabaseVersion, little-endian): a fixed header
// (magic "STSIMSID", version, endianness tag, payload size, checksum of the
// payload: a 64-bit FNV-1a over 8-byte words), then the payload: the options,
// the camera it was built for, the catalog name, and flat arrays of stars,
// patterns and bucket offsets. Loading checks magic, version, sizes and the
// checksum and copies the arrays (a few ms for ~10 MB); any mismatch throws
// InputError naming the file and what is wrong.
//
// calib/ never includes sim/: the caller turns its catalog into
// StarIdCatalogStar (id, ICRS unit vector, V magnitude).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "optics/camera.h"

namespace starsim::calib {

inline constexpr uint32_t kStarIdDatabaseVersion = 1;

struct StarIdCatalogStar {
  int64_t id = 0;                                     // catalog number (HIP, HR, ...)
  Eigen::Vector3d u_icrs = Eigen::Vector3d::UnitX();  // unit vector
  double v_mag = 0;
};

struct StarIdDatabaseOptions {
  double verify_mag_limit = 7.0;      // faintest star used to verify and refine, V
  double pattern_mag_limit = 6.0;     // faintest pattern star, V
  double pattern_separation_rad = 0;  // 0: short FOV side / 4.5 (≈ 13 pattern stars per field)
  double pattern_isolation_rad = 0;   // 0: 6 px at the camera's scale (a blend would move the centroid)
  double double_star_separation_rad = 0;  // 0: 2 px at the camera's scale
  double max_edge_rad = 0;            // 0: the short side of the camera's field of view
  double ratio_bin_width = 0.01;      // edge-ratio bin; >= 2 ratio_tolerance
  double ratio_tolerance = 0.005;     // largest |Δ ratio| a lookup accepts (tetra3's pattern_max_error)
  // The stated ranges; Validate throws InputError (file "star-id database
  // options") naming the first field out of range.
  void Validate() const;
};

// One pattern: four indices into StarIdDatabase::stars() and its largest
// edge angle (to check the focal scale).
struct StarIdPattern {
  uint32_t star[4] = {0, 0, 0, 0};
  float largest_edge_rad = 0;
};

class StarIdDatabase {
 public:
  StarIdDatabase() = default;

  // Builds the database. catalog_name is recorded (e.g. "Hipparcos V <= 8").
  // Throws InputError when the catalog holds no star bright enough, a vector
  // is not unit or finite, or the options are out of range.
  static StarIdDatabase Build(const std::vector<StarIdCatalogStar>& catalog, const optics::CameraParams& camera,
                              const StarIdDatabaseOptions& options, const std::string& catalog_name);

  // Serialise / parse (the format above). Save writes atomically (temp name,
  // then rename). Load and Parse throw InputError naming `source` on a wrong
  // magic (not a star-id database), an unknown version, a truncated file, a
  // checksum mismatch or inconsistent sizes.
  std::string Serialize() const;
  static StarIdDatabase Parse(std::string_view bytes, const std::string& source);
  void Save(const std::filesystem::path& path) const;
  static StarIdDatabase Load(const std::filesystem::path& path);

  // The lookup: calls visit(pattern) for every stored pattern whose key
  // bins the tolerance box around ratios[0..4] touches (a superset: the
  // caller checks the ratios exactly).
  template <typename Visit>
  void ForEachCandidate(const double ratios[5], Visit&& visit) const;

  const std::vector<StarIdCatalogStar>& stars() const { return stars_; }  // verification stars, brightest first
  // Whether stars()[i] has no other catalog star within pattern_isolation_rad
  // (only isolated stars refine the attitude: a blend biases the centroid).
  bool isolated(size_t i) const { return isolated_[i] != 0; }
  const std::vector<StarIdPattern>& patterns() const { return patterns_; }  // grouped by bucket
  const StarIdDatabaseOptions& options() const { return options_; }
  const optics::CameraParams& camera() const { return camera_; }
  const std::string& catalog_name() const { return catalog_name_; }
  int pattern_star_count() const { return pattern_star_count_; }
  uint64_t checksum() const { return checksum_; }
  // Short field of view the database was built for, radians.
  double field_short_rad() const;

  // Key of five ratio bins and its bucket (exposed for tests).
  static uint64_t KeyFromBins(const int bins[5]);
  uint32_t BucketFromKey(uint64_t key) const;

 private:
  void BuildTable();

  StarIdDatabaseOptions options_;
  optics::CameraParams camera_;
  std::string catalog_name_;
  std::vector<StarIdCatalogStar> stars_;
  std::vector<uint8_t> isolated_;
  std::vector<StarIdPattern> patterns_;
  std::vector<uint32_t> bucket_begin_;  // buckets + 1 offsets into patterns_
  int bucket_bits_ = 0;
  int pattern_star_count_ = 0;
  uint64_t checksum_ = 0;
};

// Six angles among four unit vectors, in the order (01, 02, 03, 12, 13, 23).
void PatternEdgesRad(const Eigen::Vector3d* u[4], double edges_rad[6]);

// Sorted edges -> the five ratios e_i / e5; returns e5.
double PatternRatios(const double edges_rad[6], double ratios[5]);

template <typename Visit>
void StarIdDatabase::ForEachCandidate(const double ratios[5], Visit&& visit) const {
  if (patterns_.empty()) return;
  const double w = options_.ratio_bin_width, tol = options_.ratio_tolerance;
  int lo[5], hi[5];
  for (int i = 0; i < 5; ++i) {
    lo[i] = static_cast<int>((ratios[i] - tol) / w);
    hi[i] = static_cast<int>((ratios[i] + tol) / w);
    if (ratios[i] - tol < 0) lo[i] = 0;
  }
  int b[5];
  for (b[0] = lo[0]; b[0] <= hi[0]; ++b[0])
    for (b[1] = lo[1]; b[1] <= hi[1]; ++b[1])
      for (b[2] = lo[2]; b[2] <= hi[2]; ++b[2])
        for (b[3] = lo[3]; b[3] <= hi[3]; ++b[3])
          for (b[4] = lo[4]; b[4] <= hi[4]; ++b[4]) {
            const uint32_t bucket = BucketFromKey(KeyFromBins(b));
            for (uint32_t p = bucket_begin_[bucket]; p < bucket_begin_[bucket + 1]; ++p) visit(patterns_[p]);
          }
}

}  // namespace starsim::calib
