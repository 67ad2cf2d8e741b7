#include "detector/pixel_format.h"

#include <cctype>
#include <cstdio>

#include "core/errors.h"

namespace starsim::detector {
namespace {

using P = PixelPacking;
using B = BayerPattern;

std::vector<PixelFormat> BuildTable() {
  // FOURCCs of linux/videodev2.h (Y12P is newer than some headers, so every
  // code is spelled out here rather than taken from the header).
  return {
      {MakeFourcc('R', 'G', 'G', 'B'), "SRGGB8", B::kRGGB, 8, P::k8Bit},
      {MakeFourcc('G', 'R', 'B', 'G'), "SGRBG8", B::kGRBG, 8, P::k8Bit},
      {MakeFourcc('G', 'B', 'R', 'G'), "SGBRG8", B::kGBRG, 8, P::k8Bit},
      {MakeFourcc('B', 'A', '8', '1'), "SBGGR8", B::kBGGR, 8, P::k8Bit},
      {MakeFourcc('R', 'G', '1', '0'), "SRGGB10", B::kRGGB, 10, P::k16BitLe},
      {MakeFourcc('B', 'A', '1', '0'), "SGRBG10", B::kGRBG, 10, P::k16BitLe},
      {MakeFourcc('G', 'B', '1', '0'), "SGBRG10", B::kGBRG, 10, P::k16BitLe},
      {MakeFourcc('B', 'G', '1', '0'), "SBGGR10", B::kBGGR, 10, P::k16BitLe},
      {MakeFourcc('p', 'R', 'A', 'A'), "SRGGB10P", B::kRGGB, 10, P::kMipi10},
      {MakeFourcc('p', 'g', 'A', 'A'), "SGRBG10P", B::kGRBG, 10, P::kMipi10},
      {MakeFourcc('p', 'G', 'A', 'A'), "SGBRG10P", B::kGBRG, 10, P::kMipi10},
      {MakeFourcc('p', 'B', 'A', 'A'), "SBGGR10P", B::kBGGR, 10, P::kMipi10},
      {MakeFourcc('R', 'G', '1', '2'), "SRGGB12", B::kRGGB, 12, P::k16BitLe},
      {MakeFourcc('B', 'A', '1', '2'), "SGRBG12", B::kGRBG, 12, P::k16BitLe},
      {MakeFourcc('G', 'B', '1', '2'), "SGBRG12", B::kGBRG, 12, P::k16BitLe},
      {MakeFourcc('B', 'G', '1', '2'), "SBGGR12", B::kBGGR, 12, P::k16BitLe},
      {MakeFourcc('p', 'R', 'C', 'C'), "SRGGB12P", B::kRGGB, 12, P::kMipi12},
      {MakeFourcc('p', 'g', 'C', 'C'), "SGRBG12P", B::kGRBG, 12, P::kMipi12},
      {MakeFourcc('p', 'G', 'C', 'C'), "SGBRG12P", B::kGBRG, 12, P::kMipi12},
      {MakeFourcc('p', 'B', 'C', 'C'), "SBGGR12P", B::kBGGR, 12, P::kMipi12},
      {MakeFourcc('R', 'G', '1', '6'), "SRGGB16", B::kRGGB, 16, P::k16BitLe},
      {MakeFourcc('G', 'R', '1', '6'), "SGRBG16", B::kGRBG, 16, P::k16BitLe},
      {MakeFourcc('G', 'B', '1', '6'), "SGBRG16", B::kGBRG, 16, P::k16BitLe},
      {MakeFourcc('B', 'Y', 'R', '2'), "SBGGR16", B::kBGGR, 16, P::k16BitLe},
      {MakeFourcc('G', 'R', 'E', 'Y'), "GREY", B::kMono, 8, P::k8Bit},
      {MakeFourcc('Y', '1', '0', ' '), "Y10", B::kMono, 10, P::k16BitLe},
      {MakeFourcc('Y', '1', '2', ' '), "Y12", B::kMono, 12, P::k16BitLe},
      {MakeFourcc('Y', '1', '6', ' '), "Y16", B::kMono, 16, P::k16BitLe},
      {MakeFourcc('Y', '1', '0', 'P'), "Y10P", B::kMono, 10, P::kMipi10},
      {MakeFourcc('Y', '1', '2', 'P'), "Y12P", B::kMono, 12, P::kMipi12},
  };
}

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string Size(int w, int h) { return std::to_string(w) + " x " + std::to_string(h); }

}  // namespace

const std::vector<PixelFormat>& SupportedPixelFormats() {
  static const std::vector<PixelFormat> table = BuildTable();
  return table;
}

std::optional<PixelFormat> FindPixelFormat(uint32_t fourcc) {
  for (const auto& f : SupportedPixelFormats()) {
    if (f.fourcc == fourcc) return f;
  }
  return std::nullopt;
}

std::optional<PixelFormat> FindPixelFormat(std::string_view text) {
  std::string name = Upper(text);
  if (name.rfind("V4L2_PIX_FMT_", 0) == 0) name = name.substr(13);
  for (const auto& f : SupportedPixelFormats()) {
    if (name == f.name) return f;
  }
  if (text.size() == 4 || (text.size() == 3 && text[0] == 'Y')) {  // "Y10" is also "Y10 "
    const char d = text.size() == 4 ? text[3] : ' ';
    return FindPixelFormat(MakeFourcc(text[0], text[1], text[2], d));
  }
  return std::nullopt;
}

std::string SupportedPixelFormatNames() {
  std::string out;
  for (const auto& f : SupportedPixelFormats()) out += (out.empty() ? "" : ", ") + std::string(f.name);
  return out;
}

PixelFormat ParsePixelFormat(std::string_view text, const std::string& file, const std::string& key) {
  if (auto f = FindPixelFormat(text)) return *f;
  throw InputError(file, key, "unsupported pixel format", std::string(text), SupportedPixelFormatNames() + " or their FOURCCs");
}

std::string FourccText(uint32_t fourcc) {
  std::string out;
  for (int i = 0; i < 4; ++i) {
    const unsigned c = (fourcc >> (8 * i)) & 0xffu;
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

size_t MinBytesPerLine(const PixelFormat& f, int width_px) {
  const size_t w = width_px > 0 ? static_cast<size_t>(width_px) : 0;
  switch (f.packing) {
    case P::k8Bit: return w;
    case P::k16BitLe: return 2 * w;
    case P::kMipi10: return (w + 3) / 4 * 5;
    case P::kMipi12: return (w + 1) / 2 * 3;
  }
  return 0;
}

Image<uint16_t> Unpack(std::span<const uint8_t> bytes, int width_px, int height_px, size_t bytes_per_line,
                       const PixelFormat& f, const std::string& source) {
  const std::string key = std::string(f.name) + " image";
  if (width_px <= 0 || height_px <= 0 || width_px > 65536 || height_px > 65536) {
    throw InputError(source, key, "image size out of range", Size(width_px, height_px), "1..65536 each");
  }
  const size_t row = MinBytesPerLine(f, width_px);
  if (bytes_per_line == 0) bytes_per_line = row;
  if (bytes_per_line < row) {
    throw InputError(source, "bytesperline", "shorter than a " + std::string(f.name) + " row of " + std::to_string(width_px) + " px",
                     std::to_string(bytes_per_line), ">= " + std::to_string(row));
  }
  const size_t needed = bytes_per_line * static_cast<size_t>(height_px - 1) + row;
  if (bytes.size() < needed) {
    throw InputError(source, key, "short buffer", std::to_string(bytes.size()) + " bytes",
                     ">= " + std::to_string(needed) + " bytes for " + Size(width_px, height_px) + " at bytesperline " +
                         std::to_string(bytes_per_line));
  }
  Image<uint16_t> dn(width_px, height_px);
  const unsigned max_dn = (1u << f.bits) - 1u;
  for (int y = 0; y < height_px; ++y) {
    const uint8_t* r = bytes.data() + static_cast<size_t>(y) * bytes_per_line;
    uint16_t* out = &dn.at(0, y);
    switch (f.packing) {
      case P::k8Bit:
        for (int x = 0; x < width_px; ++x) out[x] = r[x];
        break;
      case P::k16BitLe:
        for (int x = 0; x < width_px; ++x) {
          const unsigned v = r[2 * x] | static_cast<unsigned>(r[2 * x + 1]) << 8;
          if (v > max_dn) {
            throw InputError(source, key, "corrupt buffer: sample above the " + std::to_string(f.bits) + "-bit range at pixel (" +
                                              std::to_string(x) + ", " + std::to_string(y) + ")",
                             std::to_string(v), "0.." + std::to_string(max_dn) + " (high bits zero)");
          }
          out[x] = static_cast<uint16_t>(v);
        }
        break;
      case P::kMipi10:
        for (int x = 0; x < width_px; ++x) {
          const uint8_t* g = r + static_cast<size_t>(x / 4) * 5;
          const int k = x % 4;
          out[x] = static_cast<uint16_t>(g[k] << 2 | ((g[4] >> (2 * k)) & 0x3));
        }
        break;
      case P::kMipi12:
        for (int x = 0; x < width_px; ++x) {
          const uint8_t* g = r + static_cast<size_t>(x / 2) * 3;
          const int k = x % 2;
          out[x] = static_cast<uint16_t>(g[k] << 4 | ((g[2] >> (4 * k)) & 0xf));
        }
        break;
    }
  }
  return dn;
}

std::vector<uint8_t> Pack(const Image<uint16_t>& dn, const PixelFormat& f, size_t bytes_per_line) {
  const size_t row = MinBytesPerLine(f, dn.width);
  if (bytes_per_line == 0) bytes_per_line = row;
  if (bytes_per_line < row) {
    throw InputError("pack", "bytesperline", "shorter than a row", std::to_string(bytes_per_line), ">= " + std::to_string(row));
  }
  const unsigned max_dn = (1u << f.bits) - 1u;
  std::vector<uint8_t> bytes(bytes_per_line * static_cast<size_t>(dn.height), 0);
  for (int y = 0; y < dn.height; ++y) {
    uint8_t* r = bytes.data() + static_cast<size_t>(y) * bytes_per_line;
    for (int x = 0; x < dn.width; ++x) {
      const unsigned v = dn.at(x, y);
      if (v > max_dn) {
        throw InputError("pack", std::string(f.name), "DN above the format's range at pixel (" + std::to_string(x) + ", " +
                                                          std::to_string(y) + ")",
                         std::to_string(v), "0.." + std::to_string(max_dn));
      }
      switch (f.packing) {
        case P::k8Bit: r[x] = static_cast<uint8_t>(v); break;
        case P::k16BitLe:
          r[2 * x] = static_cast<uint8_t>(v & 0xff);
          r[2 * x + 1] = static_cast<uint8_t>(v >> 8);
          break;
        case P::kMipi10: {
          uint8_t* g = r + static_cast<size_t>(x / 4) * 5;
          const int k = x % 4;
          g[k] = static_cast<uint8_t>(v >> 2);
          g[4] = static_cast<uint8_t>(g[4] | (v & 0x3) << (2 * k));
          break;
        }
        case P::kMipi12: {
          uint8_t* g = r + static_cast<size_t>(x / 2) * 3;
          const int k = x % 2;
          g[k] = static_cast<uint8_t>(v >> 4);
          g[2] = static_cast<uint8_t>(g[2] | (v & 0xf) << (4 * k));
          break;
        }
      }
    }
  }
  return bytes;
}

BayerPattern SensorPatternForWindow(BayerPattern window_pattern, int origin_x_px, int origin_y_px) {
  if (window_pattern == B::kMono) return B::kMono;
  for (B p : {B::kGRBG, B::kRGGB, B::kGBRG, B::kBGGR}) {
    bool same = true;
    for (int y = 0; y < 2; ++y) {
      for (int x = 0; x < 2; ++x) same = same && ChannelAt(p, origin_x_px + x, origin_y_px + y) == ChannelAt(window_pattern, x, y);
    }
    if (same) return p;
  }
  return window_pattern;  // unreachable: the four phases cover every shift
}

}  // namespace starsim::detector
