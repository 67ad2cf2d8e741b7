// Star catalogs (sim/catalog.h).
//
// A Catalog is a list of stars with ICRS positions at one epoch, a V
// magnitude and, where known, a B-V colour. Three file formats are read:
//
//  * kStarsimCsv ("starsim-csv"): starsim's own compact CSV, the format of
//    the embedded default catalog data/hipparcos_v8_j2000.csv (41,411
//    Hipparcos stars with V <= 8 from XHIP, Anderson & Francis 2012, VizieR
//    V/137D, as packaged by d3-celestial 0.7.35; tools/derive_catalog.py
//    rebuilds it). Lines starting with '#' are comments and blank lines are
//    ignored; the first other line is the header
//        hip,ra_deg,dec_deg,v_mag,b_v
//    and every further line one star: HIP number, RA in [0, 360) degrees,
//    Dec in [-90, 90] degrees (ICRS, J2000.0), V in [-2, 30] and B-V in
//    [-1, 7], the last empty when unknown.
//  * kHipMain ("hip_main"): hip_main.dat of the Hipparcos main catalogue
//    (ESA 1997, CDS I/239), 78 fields H0..H77 separated by '|'. Read: HIP = H1,
//    Vmag = H5, RAdeg = H8, DEdeg = H9 (ICRS, epoch J1991.25), pmRA = H12
//    (mas/yr, times cos Dec), pmDE = H13 (mas/yr), Plx = H11 (mas), B-V =
//    H37; the J1991.25 astrometry is kept in Star::astrometry_*. Positions are
//    propagated from J1991.25 to J2000.0 (8.75 Julian years) linearly in the
//    tangent plane: u(t) = normalise(u0 + t (pmRA e_ra + pmDE e_dec)), where
//    e_ra, e_dec are the local east and north unit vectors at u0 and t is in
//    years. This is exact for uniform space motion with zero radial
//    velocity; ignoring the radial velocity (perspective acceleration) moves
//    Barnard's star, the worst case, by about 0.05 arcsec at J2000.0 and
//    almost every other star by far less than 1 mas. A blank pmRA/pmDE with a
//    position is taken as zero proper motion. The 263 entries
//    without an astrometric solution (blank RAdeg or DEdeg) and any entry
//    without Vmag are skipped and counted in Catalog::rows_skipped.
//  * kBsc5 ("bsc5"): the ASCII file `catalog` of the Yale Bright Star
//    Catalogue, 5th revised edition (Hoffleit & Warren 1991, CDS V/50),
//    fixed-width bytes (1-based, inclusive): HR 1-4, RA J2000 hours 76-77,
//    minutes 78-79, seconds 80-83, Dec sign 84, degrees 85-86, arcmin 87-88,
//    arcsec 89-90, Vmag 103-107, B-V 110-114. The positions are FK5, equinox
//    and epoch J2000.0, given to 0.1 s and 1 arcsec; FK5 J2000 agrees with
//    ICRS far below that precision (~0.02 arcsec), so they are used as ICRS.
//    Records without a J2000 position (the 14 non-stellar entries such as
//    novae and clusters) or without Vmag are skipped and counted.
//
// Bad input (a missing or unreadable file, a wrong number of fields, a
// non-numeric or out-of-range value, a catalog with no stars) throws
// starsim::InputError whose message names the file, the line ("line N"), the
// offending text and the accepted range.
//
// Example:
//   sim::Catalog hip = sim::LoadEmbeddedCatalog();
//   sim::Catalog bsc = sim::ReadCatalogFile("catalog", sim::CatalogFormat::kBsc5);
//   for (const sim::Star& s : hip.stars) Use(s.u_icrs, s.v_mag);
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace starsim::sim {

// B-V given to stars whose source has none: the solar colour.
inline constexpr double kDefaultBvMag = 0.65;

struct Star {
  int64_t id = 0;      // HIP number (Hipparcos catalogs) or HR number (BSC5)
  double ra_rad = 0;   // right ascension, ICRS, at the catalog epoch, [0, 2 pi)
  double dec_rad = 0;  // declination, ICRS, at the catalog epoch, [-pi/2, pi/2]
  double v_mag = 0;    // Johnson V magnitude
  // B-V colour index, magnitudes. When the source lacks it, has_b_v is false
  // and b_v holds kDefaultBvMag (0.65, solar) so that colour-dependent code
  // has a reasonable value; check has_b_v where the difference matters.
  double b_v = kDefaultBvMag;
  bool has_b_v = false;
  // Unit vector towards the star in ICRS: (cos d cos a, cos d sin a, sin d).
  Eigen::Vector3d u_icrs = Eigen::Vector3d::UnitX();
  // The star's astrometry at Catalog::astrometry_epoch_jyear, as the source
  // gives it, for the apparent place (sim/apparent_place.h): the position at
  // that epoch (hip_main: J1991.25, before the propagation above; the other
  // formats: ra_rad, dec_rad), proper motion in RA (times cos Dec) and Dec,
  // parallax and radial velocity. A quantity the source lacks is 0; a
  // parallax <= 0 counts as unknown (the star taken as very distant).
  double astrometry_ra_rad = 0, astrometry_dec_rad = 0;
  double pm_ra_cosdec_rad_per_yr = 0, pm_dec_rad_per_yr = 0;
  double parallax_rad = 0;
  double radial_velocity_km_per_s = 0;
};

struct Catalog {
  std::string name;         // e.g. "Hipparcos (XHIP via d3-celestial 0.7.35, V <= 8)"
  std::string id_name;      // what Star::id numbers: "HIP" or "HR"
  std::string epoch;        // epoch of the positions, "J2000.0"
  // Julian epoch (TDB) of Star::astrometry_*: 2000.0, or 1991.25 for hip_main.
  double astrometry_epoch_jyear = 2000.0;
  // Which of pm, parallax and radial velocity the source gives, e.g.
  // "proper motion, parallax" or "none" (for the truth files).
  std::string space_motion = "none";
  // Typical precision of a position at the catalog epoch, arcsec (for the
  // truth): the rounding of the source's numbers or its stated errors.
  double position_precision_arcsec = 0;
  std::string source_path;  // file it came from, or "<embedded>"
  std::vector<Star> stars;  // in file order
  // Records of the source that hold no usable star (no position or no V
  // magnitude) and were skipped; comments and blank lines are not counted.
  int64_t rows_skipped = 0;
};

enum class CatalogFormat { kStarsimCsv, kHipMain, kBsc5 };

// The default catalog, data/hipparcos_v8_j2000.csv, as linked into the
// library by sim/embedded_catalog.S (source_path "<embedded>"). Parses the
// bytes on every call (a few milliseconds).
Catalog LoadEmbeddedCatalog();

// Parses the starsim CSV format. source_name names the text in errors and
// becomes Catalog::source_path.
Catalog ParseStarsimCsv(std::string_view text, const std::string& source_name);

// Parses the text of hip_main.dat (CDS I/239); positions come out at J2000.0.
Catalog ParseHipMain(std::string_view text, const std::string& source_name);

// Parses the text of the BSC5 `catalog` file (CDS V/50).
Catalog ParseBsc5(std::string_view text, const std::string& source_name);

// Reads a catalog file in the given format. Throws InputError naming path
// when the file is missing, is not a regular file, cannot be read, or holds
// bad rows or no stars.
Catalog ReadCatalogFile(const std::filesystem::path& path, CatalogFormat format);

// "starsim-csv", "hip_main" or "bsc5" (exact, as in YAML and on the command
// line); std::nullopt for anything else.
std::optional<CatalogFormat> ParseCatalogFormat(std::string_view name);

// The inverse of ParseCatalogFormat.
std::string_view CatalogFormatName(CatalogFormat format);

// (cos d cos a, cos d sin a, sin d) for right ascension a and declination d.
Eigen::Vector3d UnitVectorFromRaDec(double ra_rad, double dec_rad);

}  // namespace starsim::sim
