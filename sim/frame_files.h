// Every frame's files, in one place (sim/frame_files.h), for sky, lab and
// dataset frames alike:
//   <stem>.fits          raw mosaic, 16-bit (BZERO 32768), with the WCS cards given (detector/fits_io.h)
//   <stem>.exr           dn (UINT) + the float layers given, the truth JSON as the attribute starsim_truth_json
//   <stem>.png           raw mosaic, 16-bit greyscale, DN unscaled
//   <stem>_preview.png   8-bit stretched preview with the markers given
//   <stem>_truth.csv     the truth CSV text given
//   <stem>_truth.json    the truth JSON given, indented
// Every file is written to a temporary name and renamed when complete.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "detector/exr_io.h"
#include "detector/fits_io.h"
#include "detector/frame.h"
#include "detector/png_io.h"

namespace starsim::sim {

struct FrameFormats {
  bool fits = true, exr = true, png16 = true, preview = true, truth = true;
};

// What a frame's files hold; pointers are not owned.
struct FrameFiles {
  const detector::Frame* frame = nullptr;
  std::vector<detector::FloatLayer> exr_layers;  // noiseless images beside dn
  std::vector<detector::FitsCard> fits_cards;    // WCS and other header cards
  detector::PreviewOptions preview;              // stretch and markers
  nlohmann::json truth_json;                     // <stem>_truth.json and the EXR attribute
  std::string truth_csv;                         // <stem>_truth.csv
};

// Writes the files `formats` selects into dir and returns their names, in
// the order above.
std::vector<std::string> WriteFrameFiles(const std::filesystem::path& dir, const std::string& stem,
                                         const FrameFiles& files, const FrameFormats& formats);

// "<prefix>_NNNN": the frame number zero-padded to at least four digits.
std::string FrameStem(const std::string& prefix, uint64_t frame);

}  // namespace starsim::sim
