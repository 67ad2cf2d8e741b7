// The conventions every output file states (core/conventions.h;
// docs/conventions.md), written once.
#pragma once

namespace starsim {

// Image coordinates: continuous, origin at the outer corner of the first
// pixel, so the centre of pixel (column i, row j) is (i + 0.5, j + 0.5); FITS
// pixel = x_px + 0.5 (1-based pixel centres).
inline constexpr const char* kPixelConvention =
    "continuous image coordinates, origin at the outer corner of the first pixel; the centre of pixel "
    "(column i, row j) is (i + 0.5, j + 0.5); FITS pixel = x_px + 0.5";

}  // namespace starsim
