// PNG frame files and previews (detector/png_io.h).
//
// WritePng16/ReadPng16 store raw DN exactly: 16-bit greyscale, big-endian as
// PNG requires, values not scaled (a 12-bit frame looks dark in a viewer; that
// is the point: the file is data, not a picture). The metadata are not stored;
// use FITS or EXR for those.
//
// WritePreviewPng8 is for eyes only: an 8-bit RGB picture of the frame with a
// percentile stretch and markers (e.g. true star positions) drawn as thin
// circles.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/image.h"

namespace starsim::detector {

// Writes dn as a 16-bit greyscale PNG atomically (zlib level 1, no row
// filter, for speed). Throws InputError naming path for an empty image, an
// unwritable destination or a libpng failure.
void WritePng16(const std::filesystem::path& path, const Image<uint16_t>& dn);

// Reads a 16-bit greyscale PNG (no alpha, no palette). Throws InputError
// naming path for a missing, truncated or corrupt file or any other format.
Image<uint16_t> ReadPng16(const std::filesystem::path& path);

// A circle in continuous image coordinates: the centre of pixel (i, j) is at
// (i + 0.5, j + 0.5).
struct PreviewMarker {
  double x_px = 0.0, y_px = 0.0;
  double radius_px = 5.0;
};

// The stretch: with lo, hi the DN at the low and high percentiles of the
// frame's histogram, a pixel of value v becomes grey
//   255 * t^gamma,  t = clamp((v - lo) / (hi - lo), 0, 1),
// a power-law stretch (gamma 0.5 is a square root, which lifts faint stars
// like an asinh stretch but keeps the order of brightness). Percentiles are
// in [0, 100] with low < high; gamma > 0.
struct PreviewOptions {
  double low_percentile = 0.5;
  double high_percentile = 99.95;
  double gamma = 0.5;
  std::vector<PreviewMarker> markers;  // drawn as 1-px green circles
};

// Writes the preview atomically. Throws InputError naming path and the option
// for options out of range (accepted ranges above; marker coordinates and
// radii must be finite, radius > 0), an empty image or an unwritable
// destination.
void WritePreviewPng8(const std::filesystem::path& path, const Image<uint16_t>& dn,
                      const PreviewOptions& options = {});

}  // namespace starsim::detector
