// Tests of sim/catalog.h and sim/star_index.h.
//
// The catalog readers are checked against values read off the source files
// by eye (the embedded CSV, hand-made fixtures in tests/sim/data laid out like
// the CDS files), the proper-motion propagation of hip_main.dat against a
// hand computation, and every kind of bad input against the message it must
// give. The cone search is checked against brute force over every star: the
// two must return the same set, element for element, because StarIndex is
// exact by construction (conservative node bounds, the same dot-product test).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/random.h"
#include "core/units.h"
#include "sim/catalog.h"
#include "sim/star_index.h"

namespace starsim::sim {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = std::numbers::pi;
// Parsing a decimal and converting degrees to radians is exact to a few ulp.
constexpr double kParseTolRad = 1e-13;

double DegFromRad(double rad) { return rad / kRadPerDeg; }

fs::path FixtureDir() {
  if (const char* root = std::getenv("STARSIM_SOURCE_DIR")) {
    return fs::path(root) / "tests" / "sim" / "data";
  }
  return fs::path(__FILE__).parent_path() / "data";
}

// Writes text to a fresh file under the test's temporary folder.
fs::path WriteTemp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(testing::TempDir()) / "starsim_catalog_test";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

const Star* FindStar(const Catalog& catalog, int64_t id) {
  for (const Star& s : catalog.stars) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

// Angle between two directions given as RA/Dec in degrees, in mas.
double SeparationMas(double ra1_deg, double dec1_deg, double ra2_deg, double dec2_deg) {
  const Eigen::Vector3d a = UnitVectorFromRaDec(ra1_deg * kRadPerDeg, dec1_deg * kRadPerDeg);
  const Eigen::Vector3d b = UnitVectorFromRaDec(ra2_deg * kRadPerDeg, dec2_deg * kRadPerDeg);
  return std::atan2(a.cross(b).norm(), a.dot(b)) / kRadPerMas;
}

// Runs f, expects an InputError, and checks that its message holds every
// fragment (file name, line, offending value, accepted range).
void ExpectInputError(const std::function<void()>& f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const std::string& fragment : fragments) {
      EXPECT_NE(what.find(fragment), std::string::npos)
          << "message lacks \"" << fragment << "\": " << what;
    }
  }
}

void ExpectStarValid(const Star& s) {
  EXPECT_GE(s.ra_rad, 0.0);
  EXPECT_LT(s.ra_rad, 2 * kPi);
  EXPECT_LE(std::abs(s.dec_rad), kPi / 2);
  // u is built from cos/sin: unit length to rounding.
  EXPECT_NEAR(s.u_icrs.norm(), 1.0, 1e-15);
  EXPECT_NEAR((s.u_icrs - UnitVectorFromRaDec(s.ra_rad, s.dec_rad)).norm(), 0.0, 1e-15);
}

// ---------------------------------------------------------------- embedded

TEST(EmbeddedCatalog, HoldsAllXhipStarsToVEightAtJ2000) {
  const Catalog catalog = LoadEmbeddedCatalog();
  EXPECT_EQ(catalog.stars.size(), 41411u);
  EXPECT_EQ(catalog.epoch, "J2000.0");
  EXPECT_EQ(catalog.id_name, "HIP");
  EXPECT_EQ(catalog.source_path, "<embedded>");
  EXPECT_EQ(catalog.name, "Hipparcos (XHIP via d3-celestial 0.7.35, V <= 8)");
  int without_b_v = 0;
  for (size_t k = 0; k < catalog.stars.size(); ++k) {
    const Star& s = catalog.stars[k];
    ExpectStarValid(s);
    EXPECT_LE(s.v_mag, 8.0);
    if (k > 0) {
      EXPECT_LT(catalog.stars[k - 1].id, s.id);  // sorted by HIP, no repeats
    }
    if (!s.has_b_v) {
      ++without_b_v;
      EXPECT_EQ(s.b_v, kDefaultBvMag);
    }
  }
  // 52 stars of d3-celestial's stars.8.json have an empty "bv".
  EXPECT_EQ(without_b_v, 52);
}

TEST(EmbeddedCatalog, GivesSiriusAtItsXhipPosition) {
  const Catalog catalog = LoadEmbeddedCatalog();
  const Star* sirius = FindStar(catalog, 32349);
  ASSERT_NE(sirius, nullptr);
  // The file gives RA/Dec to 4 decimals and V to 2; the values read back
  // must equal them to parsing precision, far inside half the last digit.
  EXPECT_NEAR(DegFromRad(sirius->ra_rad), 101.2872, 1e-10);
  EXPECT_NEAR(DegFromRad(sirius->dec_rad), -16.7161, 1e-10);
  EXPECT_DOUBLE_EQ(sirius->v_mag, -1.44);
  EXPECT_TRUE(sirius->has_b_v);
  EXPECT_DOUBLE_EQ(sirius->b_v, 0.009);
  // Sirius is the brightest star of the sky.
  for (const Star& s : catalog.stars) EXPECT_GE(s.v_mag, sirius->v_mag);
}

TEST(EmbeddedCatalog, ReportsItsParseTime) {
  // Speed is measured, not asserted (docs/design.md: benchmarks own speed).
  double best_ms = std::numeric_limits<double>::infinity();
  for (int run = 0; run < 5; ++run) {
    const auto t0 = std::chrono::steady_clock::now();
    const Catalog catalog = LoadEmbeddedCatalog();
    const auto t1 = std::chrono::steady_clock::now();
    ASSERT_EQ(catalog.stars.size(), 41411u);
    best_ms = std::min(best_ms, std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::printf("LoadEmbeddedCatalog: %.2f ms (best of 5)\n", best_ms);
  RecordProperty("load_embedded_catalog_ms", std::to_string(best_ms));
}

// ---------------------------------------------------------------- formats

TEST(CatalogFormat, ParsesTheThreeNamesAndNothingElse) {
  EXPECT_EQ(ParseCatalogFormat("starsim-csv"), CatalogFormat::kStarsimCsv);
  EXPECT_EQ(ParseCatalogFormat("hip_main"), CatalogFormat::kHipMain);
  EXPECT_EQ(ParseCatalogFormat("bsc5"), CatalogFormat::kBsc5);
  EXPECT_EQ(ParseCatalogFormat("BSC5"), std::nullopt);
  EXPECT_EQ(ParseCatalogFormat(""), std::nullopt);
  for (CatalogFormat f :
       {CatalogFormat::kStarsimCsv, CatalogFormat::kHipMain, CatalogFormat::kBsc5}) {
    EXPECT_EQ(ParseCatalogFormat(CatalogFormatName(f)), f);
  }
}

TEST(StarsimCsv, ReadsFixtureWithCommentsBlankLinesAndMissingBv) {
  const fs::path path = FixtureDir() / "starsim_fixture.csv";
  const Catalog catalog = ReadCatalogFile(path, CatalogFormat::kStarsimCsv);
  EXPECT_EQ(catalog.source_path, path.string());
  EXPECT_EQ(catalog.epoch, "J2000.0");
  ASSERT_EQ(catalog.stars.size(), 6u);
  for (const Star& s : catalog.stars) ExpectStarValid(s);
  const Star& first = catalog.stars[0];  // 2189,6.9138,-16.4126,7.82,
  EXPECT_EQ(first.id, 2189);
  EXPECT_NEAR(first.ra_rad, 6.9138 * kRadPerDeg, kParseTolRad);
  EXPECT_NEAR(first.dec_rad, -16.4126 * kRadPerDeg, kParseTolRad);
  EXPECT_DOUBLE_EQ(first.v_mag, 7.82);
  EXPECT_FALSE(first.has_b_v);
  EXPECT_EQ(first.b_v, kDefaultBvMag);
  const Star* vega = FindStar(catalog, 91262);  // 279.2347,38.7837,0.03,-0.001
  ASSERT_NE(vega, nullptr);
  EXPECT_NEAR(vega->ra_rad, 279.2347 * kRadPerDeg, kParseTolRad);
  EXPECT_NEAR(vega->dec_rad, 38.7837 * kRadPerDeg, kParseTolRad);
  EXPECT_DOUBLE_EQ(vega->v_mag, 0.03);
  EXPECT_TRUE(vega->has_b_v);
  EXPECT_DOUBLE_EQ(vega->b_v, -0.001);
  // u_icrs of Vega, by hand: cos 38.7837 deg (cos, sin)(279.2347 deg), sin 38.7837 deg.
  EXPECT_NEAR(vega->u_icrs.x(), 0.125096, 1e-6);
  EXPECT_NEAR(vega->u_icrs.y(), -0.769413, 1e-6);
  EXPECT_NEAR(vega->u_icrs.z(), 0.626382, 1e-6);
}

TEST(StarsimCsv, AcceptsCrlfLineEnds) {
  const Catalog catalog = ParseStarsimCsv(
      "# c\r\nhip,ra_deg,dec_deg,v_mag,b_v\r\n32349,101.2872,-16.7161,-1.44,0.009\r\n", "crlf.csv");
  ASSERT_EQ(catalog.stars.size(), 1u);
  EXPECT_DOUBLE_EQ(catalog.stars[0].b_v, 0.009);
}

// ---------------------------------------------------------------- hip_main

TEST(HipMain, PropagatesFixtureToJ2000MatchingHandComputation) {
  const fs::path path = FixtureDir() / "hip_main_fixture.dat";
  const Catalog catalog = ReadCatalogFile(path, CatalogFormat::kHipMain);
  EXPECT_EQ(catalog.epoch, "J2000.0");
  EXPECT_EQ(catalog.id_name, "HIP");
  ASSERT_EQ(catalog.stars.size(), 5u);
  EXPECT_EQ(catalog.rows_skipped, 1);  // HIP 62000 has no astrometric solution
  EXPECT_EQ(FindStar(catalog, 62000), nullptr);
  for (const Star& s : catalog.stars) ExpectStarValid(s);

  // Hand computation, first order in the proper motion over dt = 8.75 yr:
  //   Dec2000 = DEdeg + pmDE dt,   RA2000 = RAdeg + pmRA dt / cos(Dec_mid),
  // Dec_mid the mean of the two declinations. Its neglected second-order
  // terms are below 0.13 mas for these stars (largest for Barnard's star:
  // dRA cos d * dDec * tan d ~ 7e-3 * 90 arcsec^2 / 206265 * 0.08), and the
  // 9-decimal literals round by 0.004 mas, so 1 mas separation is the bound.
  constexpr double kHandTolMas = 1.0;
  struct Expected {
    int64_t hip;
    double ra_deg, dec_deg, v_mag, b_v;
  };
  const Expected expected[] = {
      // Barnard's star, HIP 87937: RAdeg 269.45402305, DEdeg +4.66828815,
      // pmRA -797.84, pmDE 10326.93 mas/yr.
      //   pmDE dt = 90360.64 mas = 0.025100177 deg -> Dec 4.693388327
      //   cos(4.681 deg) = 0.996664734
      //   pmRA dt / cos = -6981.10 mas / 0.996664734 = -7004.46 mas
      //                 = -0.001945684 deg -> RA 269.452077366
      {87937, 269.452077366, 4.693388327, 9.54, 1.570},
      // Sirius, HIP 32349: 101.28854105, -16.71314306, -546.01, -1223.08.
      //   pmDE dt = -10701.95 mas = -0.002972764 deg -> Dec -16.716115824
      //   pmRA dt / cos(16.7146 deg) = -4777.59 / 0.957749091 = -4988.35 mas
      //                 = -0.001385653 deg -> RA 101.287155397
      {32349, 101.287155397, -16.716115824, -1.44, 0.009},
      // Polaris, HIP 11767: 37.94614689, +89.26413805, 44.22, -11.74; near
      // the pole RA moves 0.0084 deg for 0.39 arcsec on the sky.
      //   pmDE dt = -102.73 mas -> Dec 89.264109515
      //   pmRA dt / cos(89.264124 deg) = 386.93 / 0.012843110 = 30127.3 mas -> RA 37.954515515
      {11767, 37.954515515, 89.264109515, 1.97, 0.636},
  };
  for (const Expected& e : expected) {
    SCOPED_TRACE("HIP " + std::to_string(e.hip));
    const Star* s = FindStar(catalog, e.hip);
    ASSERT_NE(s, nullptr);
    EXPECT_LT(SeparationMas(DegFromRad(s->ra_rad), DegFromRad(s->dec_rad), e.ra_deg, e.dec_deg),
              kHandTolMas);
    EXPECT_DOUBLE_EQ(s->v_mag, e.v_mag);
    EXPECT_TRUE(s->has_b_v);
    EXPECT_DOUBLE_EQ(s->b_v, e.b_v);
  }
  // Barnard's star moved 90.7 arcsec: the propagation is not a no-op.
  const Star* barnard = FindStar(catalog, 87937);
  EXPECT_GT(SeparationMas(DegFromRad(barnard->ra_rad), DegFromRad(barnard->dec_rad), 269.45402305,
                          4.66828815),
            90000.0);
}

TEST(HipMain, AgreesWithEmbeddedXhipPositionsAtJ2000) {
  // XHIP (the embedded catalog) is built on the 2007 Hipparcos reduction, so
  // its J2000 positions differ from propagated 1997 ones by a few mas; the
  // CSV rounds to 1e-4 deg (0.18 arcsec per coordinate). Without the
  // propagation Sirius would be 11.7 arcsec off.
  const Catalog hip =
      ReadCatalogFile(FixtureDir() / "hip_main_fixture.dat", CatalogFormat::kHipMain);
  const Catalog xhip = LoadEmbeddedCatalog();
  const double bound_mas = std::hypot(180.0, 180.0) + 20.0;
  for (int64_t id : {11767, 27989, 32349, 91262}) {
    SCOPED_TRACE("HIP " + std::to_string(id));
    const Star* a = FindStar(hip, id);
    const Star* b = FindStar(xhip, id);
    ASSERT_NE(a, nullptr);
    ASSERT_NE(b, nullptr);
    EXPECT_LT(SeparationMas(DegFromRad(a->ra_rad), DegFromRad(a->dec_rad), DegFromRad(b->ra_rad),
                            DegFromRad(b->dec_rad)),
              bound_mas);
  }
}

// ---------------------------------------------------------------- BSC5

TEST(Bsc5, ReadsFixtureJ2000PositionsAndSkipsNonStellarEntries) {
  const fs::path path = FixtureDir() / "bsc5_fixture.dat";
  const Catalog catalog = ReadCatalogFile(path, CatalogFormat::kBsc5);
  EXPECT_EQ(catalog.epoch, "J2000.0");
  EXPECT_EQ(catalog.id_name, "HR");
  ASSERT_EQ(catalog.stars.size(), 5u);
  EXPECT_EQ(catalog.rows_skipped, 1);  // HR 92, no position
  for (const Star& s : catalog.stars) ExpectStarValid(s);
  struct Expected {
    int64_t hr;
    double ra_deg, dec_deg, v_mag, b_v;
  };
  const Expected expected[] = {
      // 064508.9-164258: 15 (6 + 45/60 + 8.9/3600), -(16 + 42/60 + 58/3600).
      {2491, 15.0 * (6 + 45 / 60.0 + 8.9 / 3600), -(16 + 42 / 60.0 + 58 / 3600.0), -1.46, 0.00},
      // 183656.3+384701
      {7001, 15.0 * (18 + 36 / 60.0 + 56.3 / 3600), 38 + 47 / 60.0 + 1 / 3600.0, 0.03, 0.00},
      // 055510.3+072425
      {2061, 15.0 * (5 + 55 / 60.0 + 10.3 / 3600), 7 + 24 / 60.0 + 25 / 3600.0, 0.50, 1.85},
      // 023148.7+891551
      {424, 15.0 * (2 + 31 / 60.0 + 48.7 / 3600), 89 + 15 / 60.0 + 51 / 3600.0, 2.02, 0.60},
      // 053200.4-001757: the sign byte makes a 0-degree declination negative.
      {1852, 15.0 * (5 + 32 / 60.0 + 0.4 / 3600), -(17 / 60.0 + 57 / 3600.0), 2.23, -0.22},
  };
  for (const Expected& e : expected) {
    SCOPED_TRACE("HR " + std::to_string(e.hr));
    const Star* s = FindStar(catalog, e.hr);
    ASSERT_NE(s, nullptr);
    EXPECT_NEAR(s->ra_rad, e.ra_deg * kRadPerDeg, kParseTolRad);
    EXPECT_NEAR(s->dec_rad, e.dec_deg * kRadPerDeg, kParseTolRad);
    EXPECT_DOUBLE_EQ(s->v_mag, e.v_mag);
    EXPECT_TRUE(s->has_b_v);
    EXPECT_DOUBLE_EQ(s->b_v, e.b_v);
  }
}

// ---------------------------------------------------------------- bad input

constexpr const char* kHeader = "hip,ra_deg,dec_deg,v_mag,b_v\n";

Catalog ReadCsv(const fs::path& path) { return ReadCatalogFile(path, CatalogFormat::kStarsimCsv); }

TEST(CatalogBadInput, MissingFileNamesThePath) {
  const fs::path path = fs::path(testing::TempDir()) / "no_such_dir" / "no_such_catalog.csv";
  ExpectInputError([&] { ReadCsv(path); }, {path.string(), "does not exist", "starsim-csv"});
  ExpectInputError([&] { ReadCatalogFile(path, CatalogFormat::kHipMain); },
                   {"no_such_catalog.csv", "hip_main"});
}

TEST(CatalogBadInput, DirectoryIsNotACatalog) {
  const fs::path dir = WriteTemp("placeholder.txt", "").parent_path();
  ExpectInputError([&] { ReadCsv(dir); }, {dir.string(), "not a regular file"});
}

TEST(CatalogBadInput, WrongFieldCountNamesFileLineAndRow) {
  const fs::path path = WriteTemp("bad_fields.csv", std::string("# comment\n") + kHeader +
                                                        "32349,101.2872,-16.7161,-1.44,0.009\n"
                                                        "91262,279.2347,38.7837,0.03\n");
  ExpectInputError([&] { ReadCsv(path); },
                   {"bad_fields.csv", "line 4", "found 4", "91262,279.2347,38.7837,0.03"});
  const fs::path extra = WriteTemp("extra_fields.csv", std::string(kHeader) + "1,2,3,4,5,6\n");
  ExpectInputError([&] { ReadCsv(extra); }, {"extra_fields.csv", "line 2", "found 6"});
}

TEST(CatalogBadInput, NonNumericRaNamesValueAndRange) {
  const fs::path path =
      WriteTemp("bad_ra.csv", std::string(kHeader) + "32349,10x1.28,-16.7161,-1.44,0.009\n");
  ExpectInputError([&] { ReadCsv(path); }, {"bad_ra.csv", "line 2", "ra_deg is not a number",
                                            "\"10x1.28\"", "0 <= ra_deg < 360"});
  const fs::path nan = WriteTemp("nan_ra.csv", std::string(kHeader) + "32349,nan,-16.7,-1.44,\n");
  ExpectInputError([&] { ReadCsv(nan); }, {"nan_ra.csv", "\"nan\""});
}

TEST(CatalogBadInput, OutOfRangeValuesNameValueAndRange) {
  const fs::path dec =
      WriteTemp("bad_dec.csv", std::string(kHeader) + "32349,101.2872,-96.5,-1.44,0.009\n");
  ExpectInputError([&] { ReadCsv(dec); }, {"bad_dec.csv", "line 2", "dec_deg is out of range",
                                           "\"-96.5\"", "-90 <= dec_deg <= 90 degrees"});
  const fs::path ra = WriteTemp("bad_ra360.csv", std::string(kHeader) + "1,360,0,5,\n");
  ExpectInputError([&] { ReadCsv(ra); }, {"bad_ra360.csv", "\"360\"", "0 <= ra_deg < 360"});
  const fs::path v = WriteTemp("bad_v.csv", std::string(kHeader) + "1,10,0,31.5,\n");
  ExpectInputError([&] { ReadCsv(v); }, {"bad_v.csv", "\"31.5\"", "-2 <= v_mag <= 30"});
  const fs::path hip = WriteTemp("bad_hip.csv", std::string(kHeader) + "-4,10,0,5,\n");
  ExpectInputError([&] { ReadCsv(hip); }, {"bad_hip.csv", "\"-4\"", "positive integer"});
}

TEST(CatalogBadInput, EmptyCatalogsAreRejected) {
  const fs::path header_only = WriteTemp("header_only.csv", std::string("# nothing\n") + kHeader);
  ExpectInputError([&] { ReadCsv(header_only); }, {"header_only.csv", "no stars"});
  const fs::path empty = WriteTemp("empty.csv", "");
  ExpectInputError([&] { ReadCsv(empty); }, {"empty.csv", "empty", "hip,ra_deg,dec_deg,v_mag,b_v"});
  const fs::path no_header = WriteTemp("no_header.csv", "32349,101.2872,-16.7161,-1.44,0.009\n");
  ExpectInputError([&] { ReadCsv(no_header); },
                   {"no_header.csv", "line 1", "expected the header line"});
  const fs::path hip_empty = WriteTemp("hip_empty.dat", "\n");
  ExpectInputError([&] { ReadCatalogFile(hip_empty, CatalogFormat::kHipMain); },
                   {"hip_empty.dat", "no stars"});
  const fs::path bsc_empty = WriteTemp("bsc_empty.dat", "  92\n");
  ExpectInputError([&] { ReadCatalogFile(bsc_empty, CatalogFormat::kBsc5); },
                   {"bsc_empty.dat", "no stars", "1 records skipped"});
}

TEST(CatalogBadInput, HipMainRecordsAreChecked) {
  std::ifstream in(FixtureDir() / "hip_main_fixture.dat");
  std::string sirius;
  while (std::getline(in, sirius) && sirius.find("|       32349|") == std::string::npos) {
  }
  ASSERT_FALSE(sirius.empty());
  // A CSV row is not a hip_main record.
  const fs::path csv = WriteTemp("hip_csv.dat", "32349,101.2872,-16.7161,-1.44,0.009\n");
  ExpectInputError([&] { ReadCatalogFile(csv, CatalogFormat::kHipMain); },
                   {"hip_csv.dat", "line 1", "expected 78", "found 1"});
  // Corrupt RAdeg (H8, bytes 52-63).
  std::string bad = sirius;
  bad.replace(51, 12, "101.2885x105");
  const fs::path ra = WriteTemp("hip_bad_ra.dat", sirius + "\n" + bad + "\n");
  ExpectInputError([&] { ReadCatalogFile(ra, CatalogFormat::kHipMain); },
                   {"hip_bad_ra.dat", "line 2", "RAdeg (H8) is not a number", "101.2885x105"});
  // Declination beyond the pole (H9, bytes 65-76).
  bad = sirius;
  bad.replace(64, 12, "-96.71314306");
  const fs::path dec = WriteTemp("hip_bad_dec.dat", bad + "\n");
  ExpectInputError([&] { ReadCatalogFile(dec, CatalogFormat::kHipMain); },
                   {"hip_bad_dec.dat", "line 1", "DEdeg (H9) is out of range", "-96.71314306",
                    "-90 <= DEdeg (H9) <= 90 degrees"});
}

TEST(CatalogBadInput, Bsc5RecordsAreChecked) {
  std::ifstream in(FixtureDir() / "bsc5_fixture.dat");
  std::string sirius;
  while (std::getline(in, sirius) && sirius.rfind("2491", 0) != 0) {
  }
  ASSERT_FALSE(sirius.empty());
  // Truncated inside the magnitudes.
  const fs::path short_record = WriteTemp("bsc_short.dat", sirius.substr(0, 100) + "\n");
  ExpectInputError([&] { ReadCatalogFile(short_record, CatalogFormat::kBsc5); },
                   {"bsc_short.dat", "line 1", "100 bytes", "at least 107 bytes"});
  // Dec degrees (bytes 85-86) of 95.
  std::string bad = sirius;
  bad.replace(84, 2, "95");
  const fs::path dec = WriteTemp("bsc_bad_dec.dat", bad + "\n");
  ExpectInputError([&] { ReadCatalogFile(dec, CatalogFormat::kBsc5); },
                   {"bsc_bad_dec.dat", "line 1", "DEd (bytes 85-86) is out of range", "\"95\""});
  // Non-numeric RA seconds (bytes 80-83).
  bad = sirius;
  bad.replace(79, 4, "0a.9");
  const fs::path ra = WriteTemp("bsc_bad_ra.dat", bad + "\n");
  ExpectInputError([&] { ReadCatalogFile(ra, CatalogFormat::kBsc5); },
                   {"bsc_bad_ra.dat", "RAs (bytes 80-83) is not a number", "\"0a.9\""});
}

// ---------------------------------------------------------------- StarIndex

std::vector<int> BruteForceCone(const Catalog& catalog, const Eigen::Vector3d& center_icrs,
                                double radius_rad, double v_mag_limit) {
  const Eigen::Vector3d c = center_icrs.normalized();
  const double cos_radius = std::cos(radius_rad);
  std::vector<int> out;
  for (int k = 0; k < static_cast<int>(catalog.stars.size()); ++k) {
    const Star& s = catalog.stars[k];
    if (s.v_mag <= v_mag_limit && s.u_icrs.dot(c) >= cos_radius) out.push_back(k);
  }
  return out;
}

struct Cone {
  Eigen::Vector3d center_icrs;
  double radius_rad;
};

Cone ConeAt(double ra_deg, double dec_deg, double radius_deg) {
  return {UnitVectorFromRaDec(ra_deg * kRadPerDeg, dec_deg * kRadPerDeg), radius_deg * kRadPerDeg};
}

// 200 cones with centres uniform on the sphere and radii uniform in
// [0.5, 20] deg, then cones on the poles, across RA = 0 and on cube-face
// edges and corners of the index.
std::vector<Cone> TestCones() {
  const CounterRng rng(20240611, Stream::kScenarioSampling);
  std::vector<Cone> cones;
  for (int k = 0; k < 200; ++k) {
    DrawSequence draws = rng.At(0, 0, k);
    const double z = 2.0 * draws.Uniform() - 1.0;
    const double ra_rad = 2.0 * kPi * draws.Uniform();
    const double radius_deg = 0.5 + 19.5 * draws.Uniform();
    const double rho = std::sqrt(1.0 - z * z);
    cones.push_back({Eigen::Vector3d(rho * std::cos(ra_rad), rho * std::sin(ra_rad), z),
                     radius_deg * kRadPerDeg});
  }
  for (double r : {0.5, 2.0, 8.0, 20.0}) {
    cones.push_back(ConeAt(0, 90, r));
    cones.push_back(ConeAt(0, -90, r));
    cones.push_back(ConeAt(123.4, 89.6, r));
    cones.push_back(ConeAt(301.0, -89.7, r));
    cones.push_back(ConeAt(0, 0, r));
    cones.push_back(ConeAt(359.8, 25, r));
    cones.push_back(ConeAt(0.3, -40, r));
    cones.push_back({Eigen::Vector3d(1, 1, 1), r * kRadPerDeg});    // cube corner
    cones.push_back({Eigen::Vector3d(-1, 1, -1), r * kRadPerDeg});  // cube corner
    cones.push_back({Eigen::Vector3d(1, 0, -1), r * kRadPerDeg});   // cube edge
  }
  return cones;
}

TEST(StarIndex, QueryConeEqualsBruteForceOnEmbeddedCatalog) {
  const Catalog catalog = LoadEmbeddedCatalog();
  const StarIndex index(catalog);
  EXPECT_EQ(index.size(), static_cast<int>(catalog.stars.size()));
  int64_t total = 0;
  int nonempty = 0;
  for (const Cone& cone : TestCones()) {
    for (double v_limit :
         {-1.0, 2.0, 4.5, 6.0, 7.25, 8.0, std::numeric_limits<double>::infinity()}) {
      const std::vector<int> expected =
          BruteForceCone(catalog, cone.center_icrs, cone.radius_rad, v_limit);
      const std::vector<int> got = index.QueryCone(cone.center_icrs, cone.radius_rad, v_limit);
      ASSERT_EQ(got, expected) << "centre " << cone.center_icrs.transpose() << ", radius "
                               << DegFromRad(cone.radius_rad) << " deg, V <= " << v_limit;
      total += static_cast<int64_t>(got.size());
      nonempty += got.empty() ? 0 : 1;
    }
  }
  // The comparison is not vacuous.
  EXPECT_GT(total, 100000);
  EXPECT_GT(nonempty, 1000);
}

TEST(StarIndex, QueryConeIsExactForStarsOnCellBoundaries) {
  // Stars on the cube's corners, edges and face centres, and on cell edges
  // (gnomonic s = k/16), where a star could fall between two cells.
  Catalog catalog;
  for (int face_axis = 0; face_axis < 3; ++face_axis) {
    for (double sign : {-1.0, 1.0}) {
      for (int a = -16; a <= 16; a += 2) {
        for (int b = -16; b <= 16; b += 4) {
          Eigen::Vector3d v;
          v[face_axis] = sign;
          v[(face_axis + 1) % 3] = a / 16.0;
          v[(face_axis + 2) % 3] = b / 16.0;
          Star s;
          s.id = static_cast<int64_t>(catalog.stars.size()) + 1;
          s.u_icrs = v.normalized();
          s.ra_rad = std::atan2(s.u_icrs.y(), s.u_icrs.x());
          if (s.ra_rad < 0) s.ra_rad += 2 * kPi;
          s.dec_rad = std::asin(s.u_icrs.z());
          s.v_mag = static_cast<double>((a + b + 64) % 9);
          catalog.stars.push_back(s);
        }
      }
    }
  }
  const StarIndex index(catalog);
  for (const Star& target : catalog.stars) {
    for (double radius_deg : {0.01, 1.0, 3.0}) {
      const double r = radius_deg * kRadPerDeg;
      ASSERT_EQ(index.QueryCone(target.u_icrs, r, 4.0),
                BruteForceCone(catalog, target.u_icrs, r, 4.0))
          << "star " << target.id << ", radius " << radius_deg << " deg";
    }
  }
}

TEST(StarIndex, WholeSkyConeReturnsEveryStarWithinTheLimit) {
  const Catalog catalog = LoadEmbeddedCatalog();
  const StarIndex index(catalog);
  EXPECT_EQ(index.QueryCone(Eigen::Vector3d(0.3, -2, 5), kPi, 99.0).size(), catalog.stars.size());
  std::vector<int> bright;
  for (int k = 0; k < static_cast<int>(catalog.stars.size()); ++k) {
    if (catalog.stars[k].v_mag <= 3.0) bright.push_back(k);
  }
  EXPECT_EQ(index.QueryCone(Eigen::Vector3d(0, 0, 1), 4.0, 3.0), bright);
  EXPECT_TRUE(index.QueryCone(Eigen::Vector3d(0, 0, 1), kPi, -2.0).empty());
}

}  // namespace
}  // namespace starsim::sim
