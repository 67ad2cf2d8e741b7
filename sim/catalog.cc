#include "sim/catalog.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <system_error>

#include <Eigen/Geometry>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/units.h"

// The bytes of data/hipparcos_v8_j2000.csv, linked in by sim/embedded_catalog.S.
extern "C" const char starsim_embedded_catalog_begin[];
extern "C" const char starsim_embedded_catalog_end[];

namespace starsim::sim {
namespace {

namespace fs = std::filesystem;

// A catalog at J2000.0 with room for one star per line of text.
Catalog EmptyCatalog(std::string name, std::string id_name, const std::string& source_name,
                     std::string_view text) {
  Catalog catalog;
  catalog.name = std::move(name);
  catalog.id_name = std::move(id_name);
  catalog.epoch = "J2000.0";
  catalog.source_path = source_name;
  catalog.stars.reserve(static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) + 1);
  return catalog;
}

// Splits line at sep into fields (as many as fit); returns the number of
// fields the line has, which may exceed fields.size().
template <size_t N>
int SplitFields(std::string_view line, char sep, std::array<std::string_view, N>& fields) {
  int count = 0;
  size_t start = 0;
  while (true) {
    const size_t at = line.find(sep, start);
    const size_t end = at == std::string_view::npos ? line.size() : at;
    if (count < static_cast<int>(N)) fields[count] = line.substr(start, end - start);
    ++count;
    if (at == std::string_view::npos) return count;
    start = at + 1;
  }
}

constexpr double kPi = std::numbers::pi;
// hip_main.dat positions are at epoch J1991.25; J2000.0 is 8.75 Julian years later.
constexpr double kHipMainToJ2000Yr = 8.75;

// Accepted ranges, shared by every format.
constexpr double kVMagMin = -2.0, kVMagMax = 30.0;
constexpr double kBvMin = -1.0, kBvMax = 7.0;
// Barnard's star, the fastest, moves 10.4 arcsec/yr; anything far beyond is garbage.
constexpr double kPmMaxMasPerYr = 20000.0;

constexpr std::string_view kCsvHeader = "hip,ra_deg,dec_deg,v_mag,b_v";
constexpr int kCsvFields = 5;
constexpr int kHipMainFields = 78;  // H0..H77

// Splits text into lines ('\n' or "\r\n"), counting them from 1.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}

  bool Next(std::string_view* line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    *line = text_.substr(pos_, end - pos_);
    if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  int64_t number() const { return number_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int64_t number_ = 0;
};

bool IsBlankChar(char c) { return c == ' ' || c == '\t'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsBlankChar(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlankChar(s.back())) s.remove_suffix(1);
  return s;
}

bool IsBlank(std::string_view s) { return Trim(s).empty(); }

// Digits after the decimal point of a number's text ("83.8221" -> 4).
int Decimals(std::string_view s) {
  s = Trim(s);
  const size_t dot = s.find('.');
  if (dot == std::string_view::npos) return 0;
  size_t end = dot + 1;
  while (end < s.size() && s[end] >= '0' && s[end] <= '9') ++end;
  return static_cast<int>(end - dot - 1);
}

// Text of a value for an error message, quoted and shortened.
std::string Quote(std::string_view s) {
  constexpr size_t kMaxChars = 100;
  std::string out = "\"";
  out += s.substr(0, kMaxChars);
  if (s.size() > kMaxChars) out += "...";
  out += "\"";
  return out;
}

// Where a value came from, for error messages.
struct RowContext {
  const std::string& file;
  int64_t line;

  std::string Key() const { return "line " + std::to_string(line); }

  [[noreturn]] void Fail(const std::string& problem, std::string_view value,
                         const std::string& accepted) const {
    throw InputError(file, Key(), problem, Quote(value), accepted);
  }
};

// Full-field decimal number; a leading '+' is allowed, "inf"/"nan" are not.
bool ParseDouble(std::string_view s, double* out) {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && (s.front() == '+' || s.front() == '-')) return false;
  }
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, *out, std::chars_format::general);
  return ec == std::errc() && ptr == end && std::isfinite(*out);
}

bool ParseInt64(std::string_view s, int64_t* out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, *out);
  return ec == std::errc() && ptr == end;
}

// An accepted interval [min, max] (or [min, max) when max_exclusive) and how
// to spell it in a message, '@' standing for the field's name. Messages are
// composed only on failure, so a good row costs no allocation.
struct Range {
  double min, max;
  bool max_exclusive;
  std::string_view accepted;
};

constexpr Range kRaRange{0.0, 360.0, true, "0 <= @ < 360 degrees"};
constexpr Range kDecRange{-90.0, 90.0, false, "-90 <= @ <= 90 degrees"};
constexpr Range kVMagRange{kVMagMin, kVMagMax, false, "-2 <= @ <= 30 magnitudes"};
constexpr Range kBvRange{kBvMin, kBvMax, false, "-1 <= @ <= 7 magnitudes, or empty"};
constexpr Range kPmRange{-kPmMaxMasPerYr, kPmMaxMasPerYr, false,
                         "-20000 <= @ <= 20000 mas/yr, or blank"};
// Proxima Centauri, the nearest, has 768 mas; Hipparcos lists negative values.
constexpr Range kParallaxRange{-1000.0, 1000.0, false, "-1000 <= @ <= 1000 mas, or blank"};

std::string Accepted(const Range& range, std::string_view what) {
  std::string out;
  for (char c : range.accepted) {
    if (c == '@') {
      out += what;
    } else {
      out += c;
    }
  }
  return out;
}

double ParseRanged(const RowContext& ctx, std::string_view field, std::string_view what,
                   const Range& range) {
  const std::string_view text = Trim(field);
  double value = 0;
  if (!ParseDouble(text, &value)) {
    ctx.Fail(std::string(what) + " is not a number", text, Accepted(range, what));
  }
  if (!(value >= range.min && (range.max_exclusive ? value < range.max : value <= range.max))) {
    ctx.Fail(std::string(what) + " is out of range", text, Accepted(range, what));
  }
  return value;
}

int64_t ParseId(const RowContext& ctx, std::string_view field, std::string_view what) {
  const std::string_view text = Trim(field);
  int64_t id = 0;
  if (!ParseInt64(text, &id) || id <= 0) {
    ctx.Fail(std::string(what) + " is not a positive integer", text, "a positive integer");
  }
  return id;
}

// Empty field: no B-V.
std::optional<double> ParseBv(const RowContext& ctx, std::string_view field,
                              std::string_view what) {
  if (IsBlank(field)) return std::nullopt;
  return ParseRanged(ctx, field, what, kBvRange);
}

Star MakeStar(int64_t id, double ra_rad, double dec_rad, double v_mag, std::optional<double> b_v) {
  Star star;
  star.id = id;
  star.ra_rad = ra_rad;
  star.dec_rad = dec_rad;
  star.v_mag = v_mag;
  star.has_b_v = b_v.has_value();
  star.b_v = b_v.value_or(kDefaultBvMag);
  star.u_icrs = UnitVectorFromRaDec(ra_rad, dec_rad);
  star.astrometry_ra_rad = ra_rad;
  star.astrometry_dec_rad = dec_rad;
  return star;
}

// Right ascension in [0, 2 pi) and declination of a nonzero vector.
void RaDecFromVector(const Eigen::Vector3d& v, double* ra_rad, double* dec_rad) {
  double ra = std::atan2(v.y(), v.x());
  if (ra < 0) ra += 2 * kPi;
  if (ra >= 2 * kPi) ra = 0;  // -tiny + 2 pi rounds to 2 pi
  *ra_rad = ra;
  *dec_rad = std::atan2(v.z(), std::hypot(v.x(), v.y()));
}

// Moves a position by its proper motion over dt_yr, linearly in the tangent
// plane (see the header): u = normalise(u0 + dt (pm_ra e_ra + pm_dec e_dec)).
void PropagateProperMotion(double pm_ra_cosdec_rad_per_yr, double pm_dec_rad_per_yr, double dt_yr,
                           double* ra_rad, double* dec_rad) {
  const double sa = std::sin(*ra_rad), ca = std::cos(*ra_rad);
  const double sd = std::sin(*dec_rad), cd = std::cos(*dec_rad);
  const Eigen::Vector3d u0(cd * ca, cd * sa, sd);
  const Eigen::Vector3d east(-sa, ca, 0.0);
  const Eigen::Vector3d north(-sd * ca, -sd * sa, cd);
  const Eigen::Vector3d u =
      u0 + dt_yr * (pm_ra_cosdec_rad_per_yr * east + pm_dec_rad_per_yr * north);
  RaDecFromVector(u, ra_rad, dec_rad);
}

[[noreturn]] void FailNoStars(const std::string& file, int64_t rows_skipped,
                              const std::string& accepted) {
  throw InputError(file, "", "catalog holds no stars",
                   "0 stars, " + std::to_string(rows_skipped) + " records skipped", accepted);
}

// Bytes first..last (1-based, inclusive) of a fixed-width record, blank
// where the record is shorter.
std::string_view Bytes(std::string_view line, size_t first, size_t last) {
  if (line.size() < first) return {};
  return line.substr(first - 1, std::min(last, line.size()) - (first - 1));
}

}  // namespace

Eigen::Vector3d UnitVectorFromRaDec(double ra_rad, double dec_rad) {
  const double cd = std::cos(dec_rad);
  return Eigen::Vector3d(cd * std::cos(ra_rad), cd * std::sin(ra_rad), std::sin(dec_rad));
}

Catalog ParseStarsimCsv(std::string_view text, const std::string& source_name) {
  Catalog catalog = EmptyCatalog("starsim CSV catalog " + source_name, "HIP", source_name, text);

  LineCursor cursor(text);
  std::string_view line;
  bool have_header = false;
  int max_decimals = 0;
  while (cursor.Next(&line)) {
    if (!line.empty() && line.front() == '#') continue;
    if (IsBlank(line)) continue;
    const RowContext ctx{source_name, cursor.number()};
    if (!have_header) {
      if (Trim(line) != kCsvHeader) {
        ctx.Fail("expected the header line", line, std::string(kCsvHeader));
      }
      have_header = true;
      continue;
    }
    std::array<std::string_view, kCsvFields> fields;
    const int count = SplitFields(line, ',', fields);
    if (count != kCsvFields) {
      ctx.Fail("expected 5 comma-separated fields, found " + std::to_string(count), line,
               std::string(kCsvHeader));
    }
    const int64_t hip = ParseId(ctx, fields[0], "hip");
    const double ra_deg = ParseRanged(ctx, fields[1], "ra_deg", kRaRange);
    const double dec_deg = ParseRanged(ctx, fields[2], "dec_deg", kDecRange);
    max_decimals = std::max({max_decimals, Decimals(fields[1]), Decimals(fields[2])});
    const double v_mag = ParseRanged(ctx, fields[3], "v_mag", kVMagRange);
    const std::optional<double> b_v = ParseBv(ctx, fields[4], "b_v");
    catalog.stars.push_back(MakeStar(hip, ra_deg * kRadPerDeg, dec_deg * kRadPerDeg, v_mag, b_v));
  }
  if (!have_header) {
    throw InputError(source_name, "", "catalog is empty: no header line", "",
                     "the header line " + std::string(kCsvHeader) + " followed by star rows");
  }
  if (catalog.stars.empty()) {
    FailNoStars(source_name, catalog.rows_skipped, "at least one star row after the header");
  }
  // The positions' last digit (trailing zeros dropped, as tools/derive_catalog.py writes them).
  catalog.position_precision_arcsec = 3600.0 * std::pow(10.0, -max_decimals);
  return catalog;
}

Catalog LoadEmbeddedCatalog() {
  const std::string_view text(
      starsim_embedded_catalog_begin,
      static_cast<size_t>(starsim_embedded_catalog_end - starsim_embedded_catalog_begin));
  Catalog catalog = ParseStarsimCsv(text, "<embedded>");
  catalog.name = "Hipparcos (XHIP via d3-celestial 0.7.35, V <= 8)";
  return catalog;
}

Catalog ParseHipMain(std::string_view text, const std::string& source_name) {
  Catalog catalog = EmptyCatalog(
      "Hipparcos main catalogue (ESA 1997, CDS I/239), propagated to J2000.0", "HIP", source_name, text);
  catalog.astrometry_epoch_jyear = 1991.25;
  catalog.space_motion = "proper motion, parallax (no radial velocity)";
  catalog.position_precision_arcsec = 0.001;  // ~1 mas at J1991.25 (ESA 1997), plus ~1 mas/yr of pm error

  LineCursor cursor(text);
  std::string_view line;
  while (cursor.Next(&line)) {
    if (IsBlank(line)) continue;
    const RowContext ctx{source_name, cursor.number()};
    std::array<std::string_view, kHipMainFields> h;
    const int count = SplitFields(line, '|', h);
    if (count != kHipMainFields) {
      ctx.Fail("expected 78 '|'-separated fields H0..H77, found " + std::to_string(count), line,
               "a hip_main.dat record (CDS I/239)");
    }
    if (Trim(h[0]) != "H") {
      ctx.Fail("field H0 (catalogue) is not 'H'", h[0], "H");
    }
    const int64_t hip = ParseId(ctx, h[1], "HIP (H1)");
    if (IsBlank(h[8]) || IsBlank(h[9]) || IsBlank(h[5])) {
      ++catalog.rows_skipped;  // no astrometric solution, or no V magnitude
      continue;
    }
    const double v_mag = ParseRanged(ctx, h[5], "Vmag (H5)", kVMagRange);
    double ra_rad = ParseRanged(ctx, h[8], "RAdeg (H8)", kRaRange) * kRadPerDeg;
    double dec_rad = ParseRanged(ctx, h[9], "DEdeg (H9)", kDecRange) * kRadPerDeg;
    const double pm_ra_mas_per_yr =
        IsBlank(h[12]) ? 0.0 : ParseRanged(ctx, h[12], "pmRA (H12)", kPmRange);
    const double pm_dec_mas_per_yr =
        IsBlank(h[13]) ? 0.0 : ParseRanged(ctx, h[13], "pmDE (H13)", kPmRange);
    const double parallax_mas = IsBlank(h[11]) ? 0.0 : ParseRanged(ctx, h[11], "Plx (H11)", kParallaxRange);
    const std::optional<double> b_v = ParseBv(ctx, h[37], "B-V (H37)");
    const double ra_1991_rad = ra_rad, dec_1991_rad = dec_rad;
    PropagateProperMotion(pm_ra_mas_per_yr * kRadPerMas, pm_dec_mas_per_yr * kRadPerMas,
                          kHipMainToJ2000Yr, &ra_rad, &dec_rad);
    Star star = MakeStar(hip, ra_rad, dec_rad, v_mag, b_v);
    star.astrometry_ra_rad = ra_1991_rad;
    star.astrometry_dec_rad = dec_1991_rad;
    star.pm_ra_cosdec_rad_per_yr = pm_ra_mas_per_yr * kRadPerMas;
    star.pm_dec_rad_per_yr = pm_dec_mas_per_yr * kRadPerMas;
    star.parallax_rad = parallax_mas * kRadPerMas;
    catalog.stars.push_back(star);
  }
  if (catalog.stars.empty()) {
    FailNoStars(source_name, catalog.rows_skipped,
                "at least one hip_main.dat record with RAdeg, DEdeg and Vmag");
  }
  return catalog;
}

Catalog ParseBsc5(std::string_view text, const std::string& source_name) {
  Catalog catalog =
      EmptyCatalog("Yale Bright Star Catalogue, 5th revised ed. (CDS V/50)", "HR", source_name, text);
  catalog.position_precision_arcsec = 1.5;  // RA to 0.1 s (1.5 arcsec at the equator), Dec to 1 arcsec

  // A record with a position reaches at least the end of Vmag.
  constexpr size_t kMinStarRecordBytes = 107;
  LineCursor cursor(text);
  std::string_view line;
  while (cursor.Next(&line)) {
    if (IsBlank(line)) continue;
    const RowContext ctx{source_name, cursor.number()};
    const int64_t hr = ParseId(ctx, Bytes(line, 1, 4), "HR (bytes 1-4)");
    if (IsBlank(Bytes(line, 76, 77))) {
      ++catalog.rows_skipped;  // non-stellar entry without a J2000 position
      continue;
    }
    if (line.size() < kMinStarRecordBytes) {
      ctx.Fail("record is " + std::to_string(line.size()) + " bytes long", line,
               "a BSC5 record of at least 107 bytes (to the end of Vmag)");
    }
    if (IsBlank(Bytes(line, 103, 107))) {
      ++catalog.rows_skipped;  // no V magnitude
      continue;
    }
    constexpr Range kHours{0, 23, false, "an integer 0..23 hours"};
    constexpr Range kMinutes{0, 59, false, "an integer 0..59 minutes"};
    constexpr Range kSeconds{0, 60, true, "0 <= @ < 60 seconds"};
    constexpr Range kDegrees{0, 90, false, "an integer 0..90 degrees"};
    constexpr Range kArcmin{0, 59, false, "an integer 0..59 arcmin"};
    constexpr Range kArcsec{0, 59, false, "an integer 0..59 arcsec"};
    const double ra_h = ParseRanged(ctx, Bytes(line, 76, 77), "RAh (bytes 76-77)", kHours);
    const double ra_m = ParseRanged(ctx, Bytes(line, 78, 79), "RAm (bytes 78-79)", kMinutes);
    const double ra_s = ParseRanged(ctx, Bytes(line, 80, 83), "RAs (bytes 80-83)", kSeconds);
    const std::string_view sign = Bytes(line, 84, 84);
    if (sign != "+" && sign != "-") ctx.Fail("DE- (byte 84) is not a sign", sign, "'+' or '-'");
    const double de_d = ParseRanged(ctx, Bytes(line, 85, 86), "DEd (bytes 85-86)", kDegrees);
    const double de_m = ParseRanged(ctx, Bytes(line, 87, 88), "DEm (bytes 87-88)", kArcmin);
    const double de_s = ParseRanged(ctx, Bytes(line, 89, 90), "DEs (bytes 89-90)", kArcsec);
    const double ra_deg = 15.0 * (ra_h + ra_m / 60.0 + ra_s / 3600.0);
    const double dec_deg = (sign == "-" ? -1.0 : 1.0) * (de_d + de_m / 60.0 + de_s / 3600.0);
    if (!(dec_deg >= -90.0 && dec_deg <= 90.0)) {
      ctx.Fail("declination is out of range", Bytes(line, 84, 90), "-90 <= Dec <= 90 degrees");
    }
    const double v_mag =
        ParseRanged(ctx, Bytes(line, 103, 107), "Vmag (bytes 103-107)", kVMagRange);
    const std::optional<double> b_v = ParseBv(ctx, Bytes(line, 110, 114), "B-V (bytes 110-114)");
    catalog.stars.push_back(MakeStar(hr, ra_deg * kRadPerDeg, dec_deg * kRadPerDeg, v_mag, b_v));
  }
  if (catalog.stars.empty()) {
    FailNoStars(source_name, catalog.rows_skipped,
                "at least one BSC5 record with a J2000 position and Vmag");
  }
  return catalog;
}

Catalog ReadCatalogFile(const fs::path& path, CatalogFormat format) {
  const std::string file = path.string();
  const std::string accepted =
      "a catalog file in " + std::string(CatalogFormatName(format)) + " format";
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) {
    throw InputError(file, "", "catalog file does not exist", "", accepted);
  }
  if (!fs::is_regular_file(status)) {
    throw InputError(file, "", "catalog path is not a regular file", "", accepted);
  }
  const std::string text = ReadFileToString(path);
  switch (format) {
    case CatalogFormat::kStarsimCsv:
      return ParseStarsimCsv(text, file);
    case CatalogFormat::kHipMain:
      return ParseHipMain(text, file);
    case CatalogFormat::kBsc5:
      return ParseBsc5(text, file);
  }
  STARSIM_CHECK(false);
  return {};
}

std::optional<CatalogFormat> ParseCatalogFormat(std::string_view name) {
  if (name == "starsim-csv") return CatalogFormat::kStarsimCsv;
  if (name == "hip_main") return CatalogFormat::kHipMain;
  if (name == "bsc5") return CatalogFormat::kBsc5;
  return std::nullopt;
}

std::string_view CatalogFormatName(CatalogFormat format) {
  switch (format) {
    case CatalogFormat::kStarsimCsv:
      return "starsim-csv";
    case CatalogFormat::kHipMain:
      return "hip_main";
    case CatalogFormat::kBsc5:
      return "bsc5";
  }
  return "unknown";
}

}  // namespace starsim::sim
