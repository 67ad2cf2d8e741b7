// `starsim psf-map` end to end: a small grid on the default (Seidel) lens
// writes its CSV and maps; bad input exits 2 naming the key and its range.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

class PsfMapCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::getenv("STARSIM_BINARY")) GTEST_SKIP() << "STARSIM_BINARY not set (run through ctest)";
    dir_ = fs::temp_directory_path() / ("starsim_psf_map_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  int Run(const std::string& args) {
    const std::string cmd = std::string(std::getenv("STARSIM_BINARY")) + " " + args + " > " +
                            (dir_ / "stdout").string() + " 2> " + (dir_ / "stderr").string();
    const int status = std::system(cmd.c_str());
    std::ifstream in(dir_ / "stderr");
    stderr_.assign(std::istreambuf_iterator<char>(in), {});
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  fs::path dir_;
  std::string stderr_;
};

TEST_F(PsfMapCli, WritesTheFitsAndMaps) {
  ASSERT_EQ(Run("psf-map --help"), 0);
  const fs::path out = dir_ / "maps";
  ASSERT_EQ(Run("psf-map -o " + out.string() + " --grid 3x3 --channel G"), 0) << stderr_;
  for (const char* f : {"psf_map_G.csv", "psf_map_G_sigma_x.png", "psf_map_G_sigma_y.png", "psf_map_G_rho.png",
                        "psf_map_G_panel.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  // The centre of a 3x3 grid is on the axis: a round spot (ρ = 0, σx = σy);
  // the corners are ellipses with |ρ| > 0.1 (astigmatism + field curvature).
  std::ifstream csv(out / "psf_map_G.csv");
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'x') continue;
    std::stringstream ss(line);
    double v[9];
    char comma;
    for (int k = 0; k < 9; ++k) ss >> v[k] >> comma;
    const double h = v[2], sx = v[6], sy = v[7], rho = v[8];
    if (rows == 4) {
      EXPECT_LT(h, 0.01);
      EXPECT_NEAR(sx, sy, 1e-3);
      EXPECT_NEAR(rho, 0.0, 1e-3);
    }
    if (rows == 0 || rows == 8) {
      EXPECT_GT(std::fabs(rho), 0.1);
    }
    ++rows;
  }
  EXPECT_EQ(rows, 9);
}

TEST_F(PsfMapCli, BadInputExitsTwoNamingTheKey) {
  EXPECT_EQ(Run("psf-map -o " + (dir_ / "a").string() + " --grid 3"), 2);
  EXPECT_NE(stderr_.find("--grid"), std::string::npos) << stderr_;
  EXPECT_EQ(Run("psf-map -o " + (dir_ / "b").string() + " --channel Q"), 2);
  EXPECT_NE(stderr_.find("one of R, G, B"), std::string::npos) << stderr_;
  // A lens whose blur the Fourier sampling cannot hold: named, with its range.
  std::ifstream in(std::string(std::getenv("STARSIM_SOURCE_DIR")) + "/scenarios/default_sky.yaml");
  std::string yaml((std::istreambuf_iterator<char>(in)), {});
  const size_t at = yaml.find("w222_um: 0.20");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, 13, "w222_um: 90");
  std::ofstream(dir_ / "bad.yaml") << yaml;
  EXPECT_EQ(Run("render " + (dir_ / "bad.yaml").string() + " -o " + (dir_ / "c").string()), 2);
  EXPECT_NE(stderr_.find("psf.w222_um"), std::string::npos) << stderr_;
  EXPECT_NE(stderr_.find("accepted: |value| <="), std::string::npos) << stderr_;
  EXPECT_FALSE(fs::exists(dir_ / "c" / "frame_0000.fits"));
}

}  // namespace
