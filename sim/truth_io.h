// Truth files beside each synthetic sky frame (sim/truth_io.h): the CSV of
// its stars and the JSON of its attitude, camera, detector and provenance.
//
// The truth CSV has '#' comment lines (read with pandas.read_csv(path,
// comment='#')) stating the catalog, its epoch and the pixel convention, then
// one row per star whose image centre lies on the detector, faint ones
// included:
//   hip,ra_deg,dec_deg,v_mag,b_v,x_px,y_px,expected_e_r,expected_e_g,expected_e_b,
//   ideal_x_px,ideal_y_px,centroid_x_px,centroid_y_px
// (the first column is named after the catalog's identifier: hip or hr).
// x_px, y_px is the chief ray (distorted position), ideal_* the pinhole
// projection, centroid_* the centroid of the rendered PSF (sim/sky_renderer.h).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "detector/detector_model.h"
#include "optics/camera.h"
#include "sim/attitude.h"
#include "sim/catalog.h"
#include "sim/sky_renderer.h"
#include "sim/wcs.h"

namespace starsim::sim {

std::string FormatTruthCsv(const Catalog& catalog, const std::vector<StarTruth>& stars,
                           const std::vector<std::string>& extra_header_lines);

void WriteTruthCsv(const std::filesystem::path& path, const Catalog& catalog,
                   const std::vector<StarTruth>& stars,
                   const std::vector<std::string>& extra_header_lines);

// What a sky frame's truth JSON records beside the frame itself; pointers
// are not owned.
struct SkyTruthContext {
  std::string scenario_source, scenario_hash;
  uint64_t seed = 0;
  const Catalog* catalog = nullptr;
  const Attitude* attitude = nullptr;
  const optics::CameraParams* camera = nullptr;
  const detector::DetectorParams* detector = nullptr;
  nlohmann::json psf;  // the lens model and its parameters
  double exposure_s = 0.0;
};

// The truth JSON: software, scenario, catalog, attitude (quaternion and
// RA/Dec/roll), camera, detector, PSF, exposure, window and WCS fit.
nlohmann::json SkyTruthJson(const SkyTruthContext& context, const SkyFrame& frame, const WcsSummary& wcs);

}  // namespace starsim::sim
