// V4L2 pixel formats (detector/pixel_format.h): every unpacker against byte
// vectors written by hand from the kernel's format pages (the packed MIPI
// formats' bit order included), the round trip of a synthetic frame through
// every format, the errors for bad buffers, and the Bayer phase of a window.
#include "detector/pixel_format.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "core/errors.h"

namespace starsim::detector {
namespace {

using ::testing::HasSubstr;

PixelFormat F(const char* name) {
  const auto f = FindPixelFormat(name);
  EXPECT_TRUE(f.has_value()) << name;
  return *f;
}

std::vector<uint16_t> UnpackRow(std::vector<uint8_t> bytes, int width, const char* format) {
  return Unpack(bytes, width, 1, 0, F(format), "test").data;
}

std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PixelFormat, TableHasEveryFormatOfTheIssueWithItsFourcc) {
  // FOURCCs as linux/videodev2.h defines them.
  const std::vector<std::pair<const char*, const char*>> expected = {
      {"SRGGB8", "RGGB"}, {"SGRBG8", "GRBG"}, {"SGBRG8", "GBRG"}, {"SBGGR8", "BA81"},   {"SRGGB10", "RG10"},
      {"SGRBG10", "BA10"}, {"SGBRG10", "GB10"}, {"SBGGR10", "BG10"}, {"SRGGB10P", "pRAA"}, {"SGRBG10P", "pgAA"},
      {"SGBRG10P", "pGAA"}, {"SBGGR10P", "pBAA"}, {"SRGGB12", "RG12"}, {"SGRBG12", "BA12"}, {"SGBRG12", "GB12"},
      {"SBGGR12", "BG12"}, {"SRGGB12P", "pRCC"}, {"SGRBG12P", "pgCC"}, {"SGBRG12P", "pGCC"}, {"SBGGR12P", "pBCC"},
      {"SRGGB16", "RG16"}, {"SGRBG16", "GR16"}, {"SGBRG16", "GB16"}, {"SBGGR16", "BYR2"}, {"GREY", "GREY"},
      {"Y10", "Y10 "},    {"Y12", "Y12 "},    {"Y16", "Y16 "},    {"Y10P", "Y10P"},     {"Y12P", "Y12P"}};
  ASSERT_EQ(SupportedPixelFormats().size(), expected.size());
  std::set<uint32_t> codes;
  for (const auto& [name, code] : expected) {
    const PixelFormat f = F(name);
    EXPECT_EQ(FourccText(f.fourcc), code) << name;
    EXPECT_EQ(f.fourcc, MakeFourcc(code[0], code[1], code[2], code[3])) << name;
    EXPECT_EQ(FindPixelFormat(code)->name, f.name);  // by FOURCC text too
    codes.insert(f.fourcc);
  }
  EXPECT_EQ(codes.size(), expected.size());
  EXPECT_EQ(F("v4l2_pix_fmt_sgrbg12p").name, "SGRBG12P");
  EXPECT_EQ(F("Y10").fourcc, MakeFourcc('Y', '1', '0', ' '));
  EXPECT_FALSE(FindPixelFormat("YUYV"));
}

TEST(PixelFormat, BayerPhaseAndDepthOfEachFormat) {
  EXPECT_EQ(F("SGRBG10P").bayer, BayerPattern::kGRBG);
  EXPECT_EQ(F("SRGGB12").bayer, BayerPattern::kRGGB);
  EXPECT_EQ(F("SGBRG8").bayer, BayerPattern::kGBRG);
  EXPECT_EQ(F("SBGGR16").bayer, BayerPattern::kBGGR);
  EXPECT_EQ(F("Y12P").bayer, BayerPattern::kMono);
  for (const auto& f : SupportedPixelFormats()) {
    const std::string n(f.name);
    if (f.bayer != BayerPattern::kMono) {
      EXPECT_NE(n.find(BayerPatternName(f.bayer)), std::string::npos) << n;
    }
    const int bits = n.find("16") != std::string::npos ? 16 : n.find("12") != std::string::npos ? 12 : n.find("10") != std::string::npos ? 10 : 8;
    EXPECT_EQ(f.bits, bits) << n;
  }
}

TEST(PixelFormat, EightBitIsOneBytePerSample) {
  EXPECT_EQ(UnpackRow({0x00, 0x7f, 0xff}, 3, "SGRBG8"), (std::vector<uint16_t>{0, 127, 255}));
  EXPECT_EQ(UnpackRow({0x01, 0x80}, 2, "GREY"), (std::vector<uint16_t>{1, 128}));
}

TEST(PixelFormat, SixteenBitContainersAreLittleEndian) {
  EXPECT_EQ(UnpackRow({0x21, 0x03, 0xff, 0x03}, 2, "SGRBG10"), (std::vector<uint16_t>{0x321, 0x3ff}));
  EXPECT_EQ(UnpackRow({0xbc, 0x0a, 0x01, 0x00}, 2, "Y12"), (std::vector<uint16_t>{0xabc, 1}));
  EXPECT_EQ(UnpackRow({0x34, 0x12, 0xff, 0xff}, 2, "SBGGR16"), (std::vector<uint16_t>{0x1234, 0xffff}));
  EXPECT_EQ(UnpackRow({0x34, 0x12}, 1, "Y16"), (std::vector<uint16_t>{0x1234}));
}

TEST(PixelFormat, Mipi10PackedBitOrder) {
  // Bytes 0-3: bits 9:2 of samples 0-3; byte 4 = s3[1:0] s2[1:0] s1[1:0] s0[1:0]
  // from bit 7 down: 0xE4 = 11 10 01 00, so s0 low = 0, s1 = 1, s2 = 2, s3 = 3.
  const std::vector<uint16_t> expect = {0x12 << 2 | 0, 0x34 << 2 | 1, 0x56 << 2 | 2, 0x78 << 2 | 3};
  EXPECT_EQ(UnpackRow({0x12, 0x34, 0x56, 0x78, 0xE4}, 4, "SGRBG10P"), expect);
  EXPECT_EQ(UnpackRow({0x12, 0x34, 0x56, 0x78, 0xE4}, 4, "Y10P"), expect);
  // Extremes: 1023 and 0 alternating; then a row of 6 (a partial group).
  EXPECT_EQ(UnpackRow({0xff, 0x00, 0xff, 0x00, 0x33}, 4, "SRGGB10P"), (std::vector<uint16_t>{1023, 0, 1023, 0}));
  EXPECT_EQ(UnpackRow({1, 2, 3, 4, 0x00, 5, 6, 0, 0, 0x0d}, 6, "SBGGR10P"), (std::vector<uint16_t>{4, 8, 12, 16, 21, 27}));
  EXPECT_EQ(MinBytesPerLine(F("SGRBG10P"), 6), 10u);
}

TEST(PixelFormat, Mipi12PackedBitOrder) {
  // Bytes 0-1: bits 11:4 of samples 0 and 1; byte 2: s1[3:0] in bits 7:4, s0[3:0] in bits 3:0.
  EXPECT_EQ(UnpackRow({0xAB, 0xCD, 0xEF}, 2, "SGRBG12P"), (std::vector<uint16_t>{0xABF, 0xCDE}));
  EXPECT_EQ(UnpackRow({0xAB, 0xCD, 0xEF}, 2, "Y12P"), (std::vector<uint16_t>{0xABF, 0xCDE}));
  EXPECT_EQ(UnpackRow({0x00, 0xff, 0xf0, 0x80, 0x00, 0x01}, 3, "SGBRG12P"), (std::vector<uint16_t>{0x000, 0xfff, 0x801}));
}

TEST(PixelFormat, RowsFollowBytesPerLineAndPaddingIsIgnored) {
  // Two rows of 4 px of SGRBG10P, 8 bytes per line (3 padding bytes 0xEE).
  const std::vector<uint8_t> b = {0x01, 0x02, 0x03, 0x04, 0x00, 0xEE, 0xEE, 0xEE, 0x10, 0x20, 0x30, 0x40, 0xff};
  const Image<uint16_t> img = Unpack(b, 4, 2, 8, F("SGRBG10P"), "test");
  EXPECT_EQ(img.data, (std::vector<uint16_t>{4, 8, 12, 16, 0x43, 0x83, 0xc3, 0x103}));
  // The last row needs only its own bytes, not the padding after it.
  EXPECT_EQ(b.size(), 8u + 5u);
}

// A synthetic frame with every value class: 0, the maximum, and a hash of the position.
Image<uint16_t> Synthetic(int w, int h, int bits) {
  Image<uint16_t> img(w, h);
  const uint32_t max = (1u << bits) - 1u;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint32_t v = static_cast<uint32_t>(x * 2654435761u) ^ static_cast<uint32_t>(y * 40503u + 0x9e37u);
      v ^= v >> 13;
      img.at(x, y) = static_cast<uint16_t>(v & max);
    }
  }
  img.at(0, 0) = 0;
  img.at(w - 1, h - 1) = static_cast<uint16_t>(max);
  return img;
}

TEST(PixelFormat, EveryFormatRoundTripsASyntheticFrame) {
  for (const auto& f : SupportedPixelFormats()) {
    for (const auto& [w, h] : std::vector<std::pair<int, int>>{{64, 48}, {7, 5}, {1, 1}, {2592, 4}}) {
      const Image<uint16_t> img = Synthetic(w, h, f.bits);
      for (size_t pad : {size_t{0}, size_t{3}}) {
        const size_t bpl = MinBytesPerLine(f, w) + pad;
        const std::vector<uint8_t> bytes = Pack(img, f, bpl);
        ASSERT_EQ(bytes.size(), bpl * static_cast<size_t>(h));
        const Image<uint16_t> back = Unpack(bytes, w, h, bpl, f, "round trip");
        EXPECT_EQ(back.data, img.data) << f.name << " " << w << "x" << h << " pad " << pad;
      }
    }
  }
}

TEST(PixelFormat, BadBuffersAreClearErrors) {
  const PixelFormat f = F("SGRBG12P");
  const std::vector<uint8_t> row(6 * 4);  // 4 px per row -> 6 bytes per row, 4 rows
  EXPECT_THAT(ErrorOf([&] { Unpack(row, 4, 5, 0, f, "cam0 frame 3"); }),
              HasSubstr("cam0 frame 3: SGRBG12P image: short buffer (got 24 bytes; accepted: >= 30 bytes for 4 x 5 at bytesperline 6)"));
  EXPECT_THAT(ErrorOf([&] { Unpack(row, 4, 4, 5, f, "cam0"); }),
              HasSubstr("cam0: bytesperline: shorter than a SGRBG12P row of 4 px (got 5; accepted: >= 6)"));
  EXPECT_THAT(ErrorOf([&] { Unpack(row, 0, 4, 0, f, "cam0"); }), HasSubstr("image size out of range"));
  // A 12-bit sample in a 16-bit word with its high bits set: the wrong format or a damaged transfer.
  EXPECT_THAT(ErrorOf([] { Unpack(std::vector<uint8_t>{0x00, 0x00, 0x00, 0x10}, 2, 1, 0, F("SGRBG12"), "cam0"); }),
              HasSubstr("cam0: SGRBG12 image: corrupt buffer: sample above the 12-bit range at pixel (1, 0) (got 4096; accepted: 0..4095"));
  EXPECT_THAT(ErrorOf([] { Unpack(std::vector<uint8_t>{0x00, 0x04}, 1, 1, 0, F("Y10"), "cam0"); }), HasSubstr("above the 10-bit range"));
  // Packing a DN the format cannot hold.
  Image<uint16_t> img(2, 1, 0);
  img.at(1, 0) = 1024;
  EXPECT_THAT(ErrorOf([&] { Pack(img, F("SGRBG10P")); }), HasSubstr("pack: SGRBG10P: DN above the format's range at pixel (1, 0) (got 1024; accepted: 0..1023)"));
  EXPECT_THAT(ErrorOf([] { ParsePixelFormat("YUYV", "command line", "--format"); }),
              HasSubstr("command line: --format: unsupported pixel format (got YUYV; accepted: SRGGB8, SGRBG8"));
}

TEST(PixelFormat, WindowPhaseMapsOntoTheFullSensorPattern) {
  // A GRBG image read out from column 1 of the sensor: the sensor is RGGB.
  EXPECT_EQ(SensorPatternForWindow(BayerPattern::kGRBG, 1, 0), BayerPattern::kRGGB);
  EXPECT_EQ(SensorPatternForWindow(BayerPattern::kGRBG, 0, 1), BayerPattern::kBGGR);
  EXPECT_EQ(SensorPatternForWindow(BayerPattern::kGRBG, 2, 4), BayerPattern::kGRBG);
  EXPECT_EQ(SensorPatternForWindow(BayerPattern::kMono, 1, 1), BayerPattern::kMono);
  for (BayerPattern w : {BayerPattern::kGRBG, BayerPattern::kRGGB, BayerPattern::kGBRG, BayerPattern::kBGGR}) {
    for (int oy = 0; oy < 3; ++oy) {
      for (int ox = 0; ox < 3; ++ox) {
        const BayerPattern s = SensorPatternForWindow(w, ox, oy);
        for (int y = 0; y < 4; ++y) {
          for (int x = 0; x < 4; ++x) EXPECT_EQ(ChannelAt(s, ox + x, oy + y), ChannelAt(w, x, y));
        }
      }
    }
  }
}

}  // namespace
}  // namespace starsim::detector
