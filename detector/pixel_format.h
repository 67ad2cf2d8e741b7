// V4L2 raw pixel formats and their unpacking to DN (detector/pixel_format.h).
//
// The raw Bayer and monochrome formats a V4L2 camera delivers, byte order as
// the kernel's "Image Formats" pages define them (Documentation/userspace-
// api/media/v4l/pixfmt-srggb10p.rst and siblings):
//   8-bit    SRGGB8 SGRBG8 SGBRG8 SBGGR8 GREY: one byte per sample.
//   16-bit   SRGGB10/12 ..., Y10, Y12 (the sample in the low bits of a
//            little-endian 16-bit word, the unused high bits zero) and
//            SRGGB16 ..., Y16 (all 16 bits; the ADC may use fewer).
//   MIPI 10P SRGGB10P ..., Y10P: 4 samples in 5 bytes; bytes 0-3 hold bits
//            9:2 of samples 0-3, byte 4 holds their bits 1:0, sample 0 in
//            bits 1:0, sample 1 in 3:2, sample 2 in 5:4, sample 3 in 7:6.
//   MIPI 12P SRGGB12P ..., Y12P: 2 samples in 3 bytes; bytes 0-1 hold bits
//            11:4 of samples 0-1, byte 2 holds bits 3:0 of sample 0 in its
//            bits 3:0 and of sample 1 in its bits 7:4.
// Rows start every bytes_per_line bytes (V4L2 "bytesperline", >= the packed
// row length; padding bytes are ignored). A packed row whose width is not a
// multiple of the group (4 or 2 samples) ends with a whole group whose
// unused samples are zero.
//
// Bayer phase: the FOURCC names the colours of the delivered image's
// top-left 2x2 cell, which is detector/bayer.h's BayerPattern of the image
// at its own (0, 0). A frame records the full-sensor pattern plus the window
// origin (FrameMetadata::bayer, origin_x_px/origin_y_px; FITS BAYERPAT +
// XBAYROFF/YBAYROFF); SensorPatternForWindow converts when the origin is
// known. Monochrome formats map to BayerPattern::kMono.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/image.h"
#include "detector/bayer.h"

namespace starsim::detector {

enum class PixelPacking { k8Bit, k16BitLe, kMipi10, kMipi12 };

struct PixelFormat {
  uint32_t fourcc = 0;         // v4l2_fourcc(a, b, c, d) = a | b << 8 | c << 16 | d << 24
  std::string_view name;       // V4L2_PIX_FMT_ without the prefix: "SGRBG10P"
  BayerPattern bayer = BayerPattern::kMono;  // colours of the image's top-left 2x2 cell
  int bits = 8;                // significant bits per sample (the frame's adc_bits)
  PixelPacking packing = PixelPacking::k8Bit;
};

constexpr uint32_t MakeFourcc(char a, char b, char c, char d) {
  return static_cast<uint32_t>(static_cast<unsigned char>(a)) | static_cast<uint32_t>(static_cast<unsigned char>(b)) << 8 |
         static_cast<uint32_t>(static_cast<unsigned char>(c)) << 16 | static_cast<uint32_t>(static_cast<unsigned char>(d)) << 24;
}

// Every format starsim unpacks, in a fixed order (Bayer by depth, then mono).
const std::vector<PixelFormat>& SupportedPixelFormats();

std::optional<PixelFormat> FindPixelFormat(uint32_t fourcc);
// By name ("SGRBG12P", case-insensitive, an optional "V4L2_PIX_FMT_" prefix)
// or by the four-character code ("pgCC", case-sensitive).
std::optional<PixelFormat> FindPixelFormat(std::string_view name_or_fourcc);
// As FindPixelFormat, or throws InputError(file, key, ...) listing the names.
PixelFormat ParsePixelFormat(std::string_view name_or_fourcc, const std::string& file, const std::string& key);
std::string SupportedPixelFormatNames();  // "SRGGB8, SGRBG8, ..."

// "pgCC"; non-printable bytes as \xNN.
std::string FourccText(uint32_t fourcc);

// Bytes of one packed row of width samples (the smallest valid bytesperline).
size_t MinBytesPerLine(const PixelFormat& format, int width_px);

// Unpacks one image (height rows of bytes_per_line bytes; 0 = the minimum)
// to DN. Throws InputError(source, ...) for a non-positive size, a
// bytes_per_line below the row length, a buffer shorter than
// bytes_per_line * (height - 1) + row length ("short buffer"), or a sample
// of a 10/12-bit 16-bit container with its unused high bits set ("corrupt
// buffer": the wrong format or a damaged transfer).
Image<uint16_t> Unpack(std::span<const uint8_t> bytes, int width_px, int height_px, size_t bytes_per_line,
                       const PixelFormat& format, const std::string& source);

// The inverse: packs dn into rows of bytes_per_line bytes (0 = the minimum;
// padding bytes zero), height * bytes_per_line in all. Throws InputError
// (source "pack", key the format) for a DN above the format's range.
std::vector<uint8_t> Pack(const Image<uint16_t>& dn, const PixelFormat& format, size_t bytes_per_line = 0);

// The full-sensor pattern whose colour at (origin_x + x, origin_y + y) is
// window_pattern's at (x, y): what FrameMetadata::bayer records for a window
// delivered with the phase window_pattern at that origin.
BayerPattern SensorPatternForWindow(BayerPattern window_pattern, int origin_x_px, int origin_y_px);

}  // namespace starsim::detector
