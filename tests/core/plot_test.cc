// Plots are real PNG files of the requested size, written atomically.
#include "core/plot.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace starsim::plot {
namespace {

struct PngSize {
  bool is_png = false;
  uint32_t width = 0, height = 0;
};

// The PNG signature and the IHDR chunk's big-endian width and height.
PngSize ReadPngSize(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  PngSize s;
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  s.is_png = in.gcount() == 24 && std::equal(sig, sig + 8, h);
  auto be32 = [&](int o) { return (uint32_t{h[o]} << 24) | (uint32_t{h[o + 1]} << 16) | (uint32_t{h[o + 2]} << 8) | h[o + 3]; };
  s.width = be32(16);
  s.height = be32(20);
  return s;
}

std::filesystem::path TempDir() {
  auto dir = std::filesystem::temp_directory_path() / ("starsim_plot_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Plot, LinePlotIsPngOfRequestedSizeAndLeavesNoTemporaryFile) {
  const auto dir = TempDir();
  Figure f{"Photon transfer", "mean (DN)", "variance (DN^2)"};
  f.log_x = f.log_y = true;
  f.width_px = 640;
  f.height_px = 480;
  Series s{"G", {}, {}, Style::kPoints};
  for (int i = 1; i <= 20; ++i) {
    s.x.push_back(i * 100.0);
    s.y.push_back(0.5 * i * 100.0 + 4.0);
  }
  f.series.push_back(s);
  f.series.push_back({"fit", {1.0, 2000.0}, {4.5, 1004.0}, Style::kDashed});
  f.series.push_back({"", {0.0, -1.0}, {1.0, 2.0}, Style::kLine});  // all dropped on log axes
  WriteLinePlot((dir / "ptc.png").string(), f);
  const PngSize size = ReadPngSize(dir / "ptc.png");
  EXPECT_TRUE(size.is_png);
  EXPECT_EQ(size.width, 640u);
  EXPECT_EQ(size.height, 480u);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(Plot, MapAndPanelArePngs) {
  const auto dir = TempDir();
  Map m{"sigma_x", "x (px)", "y (px)", "px", 8, 6, {}, 0, 2592, 0, 1944};
  for (int i = 0; i < 48; ++i) m.values.push_back(i == 5 ? NAN : std::sin(0.3 * i));
  WriteMapPlot((dir / "map.png").string(), m);
  WriteMapPanel((dir / "panel.png").string(), {m, m, m}, 1500, 500);
  EXPECT_TRUE(ReadPngSize(dir / "map.png").is_png);
  const PngSize panel = ReadPngSize(dir / "panel.png");
  EXPECT_TRUE(panel.is_png);
  EXPECT_EQ(panel.width, 1500u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace starsim::plot
