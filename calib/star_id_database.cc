#include "calib/star_id_database.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include <Eigen/Geometry>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace starsim::calib {

namespace {

constexpr char kMagic[8] = {'S', 'T', 'S', 'I', 'M', 'S', 'I', 'D'};
constexpr uint32_t kEndianTag = 0x01020304u;
constexpr size_t kHeaderBytes = 8 + 4 + 4 + 8 + 8;  // magic, version, endian, payload size, checksum

double AngleRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// 64-bit FNV-1a over little-endian 8-byte words (the tail zero-padded): one
// multiply per 8 bytes, so a 10 MB payload hashes in about a millisecond.
uint64_t Checksum(std::string_view bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    uint64_t w;
    std::memcpy(&w, bytes.data() + i, 8);
    h = (h ^ w) * 0x100000001b3ull;
  }
  uint64_t w = 0;
  std::memcpy(&w, bytes.data() + i, bytes.size() - i);
  h = (h ^ w ^ bytes.size()) * 0x100000001b3ull;
  return h;
}

void CheckRange(const char* key, double v, double lo, double hi, const char* accepted) {
  if (!(v >= lo && v <= hi)) throw InputError("star-id database options", key, "out of range", FormatValue(v), accepted);
}

// Resolves the zero ("from the camera") defaults.
StarIdDatabaseOptions Resolve(StarIdDatabaseOptions o, const optics::Camera& camera) {
  const double px_rad = camera.params().pitch_m / camera.params().focal_length_m;
  const double short_rad = camera.FieldOfViewRad().minCoeff();
  if (o.pattern_separation_rad == 0) o.pattern_separation_rad = short_rad / 4.5;
  if (o.pattern_isolation_rad == 0) o.pattern_isolation_rad = 6 * px_rad;
  if (o.double_star_separation_rad == 0) o.double_star_separation_rad = 2 * px_rad;
  if (o.max_edge_rad == 0) o.max_edge_rad = short_rad;
  return o;
}

// Neighbour search by the z coordinate: two stars within θ differ in z by at
// most θ, so a sorted z list and a binary-searched window replace the
// quadratic scan (the build stays well under a second for 4·10^4 stars).
class ZIndex {
 public:
  explicit ZIndex(const std::vector<StarIdCatalogStar>& stars) : stars_(stars), order_(stars.size()) {
    std::iota(order_.begin(), order_.end(), 0u);
    std::sort(order_.begin(), order_.end(), [&](uint32_t a, uint32_t b) { return stars[a].u_icrs.z() < stars[b].u_icrs.z(); });
    for (uint32_t i : order_) z_.push_back(stars[i].u_icrs.z());
  }
  // Calls f(index) for every star within angle_rad of u (u itself included).
  template <typename F> void ForNear(const Eigen::Vector3d& u, double angle_rad, F&& f) const {
    const double c = std::cos(angle_rad);
    auto it = std::lower_bound(z_.begin(), z_.end(), u.z() - angle_rad);
    for (size_t k = static_cast<size_t>(it - z_.begin()); k < z_.size() && z_[k] <= u.z() + angle_rad; ++k) {
      if (stars_[order_[k]].u_icrs.dot(u) >= c) f(order_[k]);
    }
  }

 private:
  const std::vector<StarIdCatalogStar>& stars_;
  std::vector<uint32_t> order_;
  std::vector<double> z_;
};

// The verification stars: V <= limit, brightest first, the fainter member of
// each close pair dropped.
std::vector<StarIdCatalogStar> SelectStars(std::vector<StarIdCatalogStar> all, double mag_limit, double sep_rad) {
  std::erase_if(all, [&](const StarIdCatalogStar& s) { return !(s.v_mag <= mag_limit); });
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.v_mag < b.v_mag; });
  const ZIndex index(all);
  std::vector<StarIdCatalogStar> kept;
  for (uint32_t i = 0; i < all.size(); ++i) {
    bool brighter_near = false;  // a brighter star (earlier index) within sep
    index.ForNear(all[i].u_icrs, sep_rad, [&](uint32_t j) { brighter_near = brighter_near || j < i; });
    if (!brighter_near) kept.push_back(all[i]);
  }
  return kept;
}

void Put(std::string& out, const void* p, size_t n) { out.append(static_cast<const char*>(p), n); }
template <typename T> void Put(std::string& out, const T& v) { Put(out, &v, sizeof v); }

class Reader {
 public:
  Reader(std::string_view bytes, const std::string& source) : bytes_(bytes), source_(source) {}
  void Get(void* p, size_t n) {
    if (n > bytes_.size() - pos_) throw InputError(source_, "star-id database", "truncated or inconsistent sizes");
    std::memcpy(p, bytes_.data() + pos_, n);
    pos_ += n;
  }
  template <typename T> T Get() { T v; Get(&v, sizeof v); return v; }
  size_t remaining() const { return bytes_.size() - pos_; }

 private:
  std::string_view bytes_;
  const std::string& source_;
  size_t pos_ = 0;
};

}  // namespace

void StarIdDatabaseOptions::Validate() const {
  CheckRange("verify_mag_limit", verify_mag_limit, -2, 30, "[-2, 30] V");
  CheckRange("pattern_mag_limit", pattern_mag_limit, -2, verify_mag_limit, "[-2, verify_mag_limit] V");
  CheckRange("pattern_separation_rad", pattern_separation_rad, 0, 1, "[0, 1] rad (0 = from the camera)");
  CheckRange("pattern_isolation_rad", pattern_isolation_rad, 0, 0.01, "[0, 0.01] rad (0 = from the camera)");
  CheckRange("double_star_separation_rad", double_star_separation_rad, 0, 0.01, "[0, 0.01] rad (0 = from the camera)");
  CheckRange("max_edge_rad", max_edge_rad, 0, 1.5, "[0, 1.5] rad (0 = from the camera)");
  CheckRange("ratio_tolerance", ratio_tolerance, 1e-4, 0.05, "[1e-4, 0.05]");
  CheckRange("ratio_bin_width", ratio_bin_width, 2 * ratio_tolerance, 0.2, "[2 ratio_tolerance, 0.2]");
}

void PatternEdgesRad(const Eigen::Vector3d* u[4], double e[6]) {
  e[0] = AngleRad(*u[0], *u[1]);
  e[1] = AngleRad(*u[0], *u[2]);
  e[2] = AngleRad(*u[0], *u[3]);
  e[3] = AngleRad(*u[1], *u[2]);
  e[4] = AngleRad(*u[1], *u[3]);
  e[5] = AngleRad(*u[2], *u[3]);
}

double PatternRatios(const double edges_rad[6], double ratios[5]) {
  double s[6];
  std::copy(edges_rad, edges_rad + 6, s);
  std::sort(s, s + 6);
  for (int i = 0; i < 5; ++i) ratios[i] = s[5] > 0 ? s[i] / s[5] : 0;
  return s[5];
}

uint64_t StarIdDatabase::KeyFromBins(const int bins[5]) {
  uint64_t k = 0;
  for (int i = 0; i < 5; ++i) k = k * 1000003ull + static_cast<uint64_t>(bins[i]);
  return k;
}

uint32_t StarIdDatabase::BucketFromKey(uint64_t key) const {
  return static_cast<uint32_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - bucket_bits_));
}

double StarIdDatabase::field_short_rad() const { return optics::Camera(camera_).FieldOfViewRad().minCoeff(); }

StarIdDatabase StarIdDatabase::Build(const std::vector<StarIdCatalogStar>& catalog, const optics::CameraParams& camera_params,
                                     const StarIdDatabaseOptions& options_in, const std::string& catalog_name) {
  options_in.Validate();
  for (const StarIdCatalogStar& s : catalog) {
    if (!s.u_icrs.allFinite() || std::fabs(s.u_icrs.norm() - 1) > 1e-9 || !std::isfinite(s.v_mag)) {
      throw InputError(catalog_name, "star " + std::to_string(s.id), "direction must be a finite unit vector and V finite");
    }
  }
  const optics::Camera camera(camera_params);
  StarIdDatabase db;
  db.options_ = Resolve(options_in, camera);
  db.camera_ = camera_params;
  db.catalog_name_ = catalog_name;
  db.stars_ = SelectStars(catalog, db.options_.verify_mag_limit, db.options_.double_star_separation_rad);
  // Isolated: no other catalog star (any magnitude) within pattern_isolation
  // (a blend would move the centroid). Pattern stars: bright, isolated,
  // thinned brightest first.
  const ZIndex all(catalog);
  db.isolated_.assign(db.stars_.size(), 1);
  for (size_t i = 0; i < db.stars_.size(); ++i) {
    all.ForNear(db.stars_[i].u_icrs, db.options_.pattern_isolation_rad, [&](uint32_t j) {
      if (catalog[j].id != db.stars_[i].id) db.isolated_[i] = 0;
    });
  }
  const double cos_sep = std::cos(db.options_.pattern_separation_rad);
  std::vector<uint32_t> pattern_stars;
  for (uint32_t i = 0; i < db.stars_.size(); ++i) {
    const StarIdCatalogStar& s = db.stars_[i];
    if (s.v_mag > db.options_.pattern_mag_limit) break;  // stars_ is sorted by V
    bool ok = db.isolated_[i] != 0;
    for (uint32_t k : pattern_stars) {
      if (!ok) break;
      if (db.stars_[k].u_icrs.dot(s.u_icrs) > cos_sep) ok = false;
    }
    if (ok) pattern_stars.push_back(i);
  }
  if (pattern_stars.size() < 4) {
    throw InputError(catalog_name, "catalog", "too few stars for patterns", std::to_string(pattern_stars.size()),
                     ">= 4 stars with V <= pattern_mag_limit");
  }
  db.pattern_star_count_ = static_cast<int>(pattern_stars.size());
  // Patterns: 4-subsets with all six angles <= max_edge (neighbour lists first).
  const double cos_edge = std::cos(db.options_.max_edge_rad);
  const size_t np = pattern_stars.size();
  std::vector<std::vector<uint32_t>> near(np);  // later pattern stars within max_edge
  for (size_t a = 0; a < np; ++a) {
    for (size_t b = a + 1; b < np; ++b) {
      if (db.stars_[pattern_stars[a]].u_icrs.dot(db.stars_[pattern_stars[b]].u_icrs) >= cos_edge) near[a].push_back(static_cast<uint32_t>(b));
    }
  }
  auto close = [&](size_t a, size_t b) {
    return db.stars_[pattern_stars[a]].u_icrs.dot(db.stars_[pattern_stars[b]].u_icrs) >= cos_edge;
  };
  for (size_t a = 0; a < np; ++a) {
    const auto& n = near[a];
    for (size_t i = 0; i < n.size(); ++i)
      for (size_t j = i + 1; j < n.size(); ++j) {
        if (!close(n[i], n[j])) continue;
        for (size_t k = j + 1; k < n.size(); ++k) {
          if (!close(n[i], n[k]) || !close(n[j], n[k])) continue;
          StarIdPattern p;
          p.star[0] = pattern_stars[a], p.star[1] = pattern_stars[n[i]];
          p.star[2] = pattern_stars[n[j]], p.star[3] = pattern_stars[n[k]];
          db.patterns_.push_back(p);
        }
      }
  }
  db.BuildTable();
  db.checksum_ = Checksum(db.Serialize().substr(kHeaderBytes));
  return db;
}

// Buckets: the next power of two >= the pattern count; patterns sorted by
// bucket so a bucket is a contiguous range (CSR).
void StarIdDatabase::BuildTable() {
  bucket_bits_ = 1;
  while ((size_t{1} << bucket_bits_) < patterns_.size()) ++bucket_bits_;
  const uint32_t buckets = 1u << bucket_bits_;
  std::vector<uint32_t> bucket_of(patterns_.size());
  for (size_t i = 0; i < patterns_.size(); ++i) {
    StarIdPattern& p = patterns_[i];
    const Eigen::Vector3d* u[4];
    for (int k = 0; k < 4; ++k) u[k] = &stars_[p.star[k]].u_icrs;
    double e[6], r[5];
    p.largest_edge_rad = static_cast<float>(PatternRatios((PatternEdgesRad(u, e), e), r));
    int bins[5];
    for (int k = 0; k < 5; ++k) bins[k] = static_cast<int>(r[k] / options_.ratio_bin_width);
    bucket_of[i] = BucketFromKey(KeyFromBins(bins));
  }
  std::vector<uint32_t> order(patterns_.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return bucket_of[a] < bucket_of[b]; });
  std::vector<StarIdPattern> sorted(patterns_.size());
  bucket_begin_.assign(buckets + 1, 0);
  for (size_t i = 0; i < order.size(); ++i) {
    sorted[i] = patterns_[order[i]];
    ++bucket_begin_[size_t{bucket_of[order[i]]} + 1];
  }
  for (uint32_t b = 0; b < buckets; ++b) bucket_begin_[b + 1] += bucket_begin_[b];
  patterns_ = std::move(sorted);
}

std::string StarIdDatabase::Serialize() const {
  std::string payload;
  Put(payload, options_);  // trivially copyable doubles
  const optics::CameraParams& c = camera_;
  for (double v : {double(c.width_px), double(c.height_px), c.pitch_m, c.focal_length_m, c.aperture_diameter_m,
                   c.optics_transmission, c.principal_x_px, c.principal_y_px, double(c.distortion.model), c.distortion.k,
                   c.distortion.k1, c.distortion.k2, c.distortion.k3, c.distortion.p1, c.distortion.p2,
                   c.distortion.center_x_px, c.distortion.center_y_px}) {
    Put(payload, v);
  }
  Put(payload, static_cast<uint64_t>(catalog_name_.size()));
  Put(payload, catalog_name_.data(), catalog_name_.size());
  Put(payload, static_cast<int32_t>(bucket_bits_));
  Put(payload, static_cast<int32_t>(pattern_star_count_));
  Put(payload, static_cast<uint64_t>(stars_.size()));
  for (const StarIdCatalogStar& s : stars_) {
    Put(payload, s.id);
    Put(payload, s.u_icrs.x()), Put(payload, s.u_icrs.y()), Put(payload, s.u_icrs.z());
    Put(payload, s.v_mag);
  }
  Put(payload, isolated_.data(), isolated_.size());
  Put(payload, static_cast<uint64_t>(patterns_.size()));
  Put(payload, patterns_.data(), patterns_.size() * sizeof(StarIdPattern));
  Put(payload, bucket_begin_.data(), bucket_begin_.size() * sizeof(uint32_t));
  std::string out;
  Put(out, kMagic, 8);
  Put(out, kStarIdDatabaseVersion);
  Put(out, kEndianTag);
  Put(out, static_cast<uint64_t>(payload.size()));
  Put(out, Checksum(payload));
  return out + payload;
}

StarIdDatabase StarIdDatabase::Parse(std::string_view bytes, const std::string& source) {
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic, 8) != 0) {
    throw InputError(source, "star-id database", "not a starsim star-id database (wrong magic)", "", "a file written by `starsim star-id database`");
  }
  Reader h(bytes.substr(8, kHeaderBytes - 8), source);
  const auto version = h.Get<uint32_t>(), endian = h.Get<uint32_t>();
  const auto size = h.Get<uint64_t>(), sum = h.Get<uint64_t>();
  if (version != kStarIdDatabaseVersion) {
    throw InputError(source, "version", "unsupported star-id database version", std::to_string(version), std::to_string(kStarIdDatabaseVersion));
  }
  if (endian != kEndianTag) throw InputError(source, "star-id database", "written on a machine of the other byte order");
  const std::string_view payload = bytes.substr(kHeaderBytes);
  if (payload.size() != size) {
    throw InputError(source, "star-id database", "size does not match its header (truncated?)", std::to_string(payload.size()), std::to_string(size));
  }
  if (Checksum(payload) != sum) throw InputError(source, "checksum", "star-id database is corrupt (checksum mismatch)");
  Reader r(payload, source);
  StarIdDatabase db;
  db.checksum_ = sum;
  db.options_ = r.Get<StarIdDatabaseOptions>();
  optics::CameraParams& c = db.camera_;
  c.width_px = static_cast<int>(r.Get<double>()), c.height_px = static_cast<int>(r.Get<double>());
  c.pitch_m = r.Get<double>(), c.focal_length_m = r.Get<double>(), c.aperture_diameter_m = r.Get<double>();
  c.optics_transmission = r.Get<double>(), c.principal_x_px = r.Get<double>(), c.principal_y_px = r.Get<double>();
  c.distortion.model = static_cast<optics::DistortionModel>(static_cast<int>(r.Get<double>()));
  for (double* v : {&c.distortion.k, &c.distortion.k1, &c.distortion.k2, &c.distortion.k3, &c.distortion.p1,
                    &c.distortion.p2, &c.distortion.center_x_px, &c.distortion.center_y_px}) {
    *v = r.Get<double>();
  }
  const auto name_size = r.Get<uint64_t>();
  if (name_size > r.remaining()) throw InputError(source, "star-id database", "truncated or inconsistent sizes");
  db.catalog_name_.resize(name_size);
  r.Get(db.catalog_name_.data(), name_size);
  db.bucket_bits_ = r.Get<int32_t>();
  db.pattern_star_count_ = r.Get<int32_t>();
  const auto n_stars = r.Get<uint64_t>();
  if (db.bucket_bits_ < 1 || db.bucket_bits_ > 31 || n_stars > r.remaining() / 41) {
    throw InputError(source, "star-id database", "inconsistent sizes");
  }
  db.stars_.resize(n_stars);
  for (StarIdCatalogStar& s : db.stars_) {
    s.id = r.Get<int64_t>();
    s.u_icrs.x() = r.Get<double>(), s.u_icrs.y() = r.Get<double>(), s.u_icrs.z() = r.Get<double>();
    s.v_mag = r.Get<double>();
  }
  db.isolated_.resize(n_stars);
  r.Get(db.isolated_.data(), n_stars);
  const auto n_patterns = r.Get<uint64_t>();
  const size_t buckets = size_t{1} << db.bucket_bits_;
  if (n_patterns > r.remaining() / sizeof(StarIdPattern) ||
      r.remaining() != n_patterns * sizeof(StarIdPattern) + (buckets + 1) * sizeof(uint32_t)) {
    throw InputError(source, "star-id database", "inconsistent sizes");
  }
  db.patterns_.resize(n_patterns);
  r.Get(db.patterns_.data(), n_patterns * sizeof(StarIdPattern));
  db.bucket_begin_.resize(buckets + 1);
  r.Get(db.bucket_begin_.data(), db.bucket_begin_.size() * sizeof(uint32_t));
  // Indices must stay inside their arrays (a checksum collision or a
  // hand-made file must not make the solver read out of bounds).
  if (db.bucket_begin_.front() != 0 || db.bucket_begin_.back() != n_patterns ||
      !std::is_sorted(db.bucket_begin_.begin(), db.bucket_begin_.end())) {
    throw InputError(source, "star-id database", "inconsistent bucket table");
  }
  for (const StarIdPattern& p : db.patterns_) {
    for (uint32_t k : p.star) {
      if (k >= n_stars) throw InputError(source, "star-id database", "pattern refers to a missing star");
    }
  }
  return db;
}

void StarIdDatabase::Save(const std::filesystem::path& path) const { WriteTextAtomically(path, Serialize()); }

StarIdDatabase StarIdDatabase::Load(const std::filesystem::path& path) { return Parse(ReadFileToString(path), path.string()); }

}  // namespace starsim::calib
