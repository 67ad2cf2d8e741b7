#include "sim/truth_io.h"

#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/atomic_file.h"

namespace starsim::sim {

std::string FormatTruthCsv(const Catalog& catalog, const std::vector<StarTruth>& stars,
                           const std::vector<std::string>& extra_header_lines) {
  std::string id_column = catalog.id_name;
  for (char& ch : id_column) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  std::string out;
  out += "# starsim truth: one row per catalog star whose image centre lies on the detector\n";
  out += "# catalog: " + catalog.name + "; epoch " + catalog.epoch + " (ICRS)\n";
  out += "# pixel convention: continuous image coordinates, origin at the outer corner of the first pixel;"
         " the centre of pixel (column i, row j) is (i + 0.5, j + 0.5); FITS pixel = x_px + 0.5\n";
  out += "# expected_e_*: mean electrons of the whole star if every pixel had that colour filter"
         " (before noise; multiply by the PSF fraction per pixel)\n";
  out += "# x_px, y_px: chief ray (pinhole + lens distortion, incl. Seidel W311), where the PSF is centred;"
         " ideal_*: pinhole projection; centroid_*: electron-weighted centroid of the rendered PSF"
         " (differs from the chief ray under coma)\n";
  for (const auto& line : extra_header_lines) out += "# " + line + "\n";
  out += id_column +
         ",ra_deg,dec_deg,v_mag,b_v,x_px,y_px,expected_e_r,expected_e_g,expected_e_b,ideal_x_px,ideal_y_px,"
         "centroid_x_px,centroid_y_px\n";
  char row[480];
  for (const StarTruth& t : stars) {
    const Star& s = catalog.stars[t.star_index];
    char b_v[16] = "";
    if (s.has_b_v) std::snprintf(b_v, sizeof b_v, "%.3f", s.b_v);
    std::snprintf(row, sizeof row, "%lld,%.7f,%.7f,%.3f,%s,%.6f,%.6f,%.6g,%.6g,%.6g,%.6f,%.6f,%.6f,%.6f\n",
                  static_cast<long long>(s.id), s.ra_rad * 180.0 / M_PI, s.dec_rad * 180.0 / M_PI,
                  s.v_mag, b_v, t.x_px, t.y_px, t.expected_e[0], t.expected_e[1], t.expected_e[2],
                  t.ideal_x_px, t.ideal_y_px, t.centroid_x_px, t.centroid_y_px);
    out += row;
  }
  return out;
}

void WriteTruthCsv(const std::filesystem::path& path, const Catalog& catalog,
                   const std::vector<StarTruth>& stars,
                   const std::vector<std::string>& extra_header_lines) {
  WriteTextAtomically(path, FormatTruthCsv(catalog, stars, extra_header_lines));
}

}  // namespace starsim::sim
