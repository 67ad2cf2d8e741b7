// libFuzzer target: the V4L2 pixel-format unpackers (detector/pixel_format.h).
// Bytes 0-5 pick the format, width, height and row padding; the rest is the
// buffer. A buffer that unpacks must pack back to the same samples; bad
// input must throw InputError only.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "core/errors.h"
#include "detector/pixel_format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace starsim::detector;
  if (size < 6) return 0;
  const auto& formats = SupportedPixelFormats();
  const PixelFormat& format = formats[data[0] % formats.size()];
  const int width_px = data[1] % 64 + (data[5] & 0x80 ? -1 : 0);  // 0 and -1 must be rejected
  const int height_px = data[2] % 64;
  const size_t padding = data[3] % 8;
  const bool minimal_stride = data[4] & 1;
  const std::span<const uint8_t> bytes(data + 6, size - 6);
  try {
    const size_t stride = minimal_stride || width_px < 1 ? 0 : MinBytesPerLine(format, width_px) + padding;
    const starsim::Image<uint16_t> dn = Unpack(bytes, width_px, height_px, stride, format, "fuzz");
    const starsim::Image<uint16_t> again = Unpack(Pack(dn, format), width_px, height_px, 0, format, "fuzz");
    for (int y = 0; y < height_px; ++y) {
      for (int x = 0; x < width_px; ++x) {
        if (dn.at(x, y) != again.at(x, y)) std::abort();  // pack(unpack(b)) must round-trip
      }
    }
  } catch (const starsim::InputError&) {
  }
  return 0;
}
