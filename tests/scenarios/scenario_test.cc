// Scenario parsing and the starsim command's handling of bad input: each case
// names the file, key, value and accepted range, exits non-zero and leaves no
// files behind.
#include "scenarios/scenario.h"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "scenarios/run_sky.h"

namespace starsim::scenarios {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseSkyScenario(yaml, "bad.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(Scenario, DefaultIsTheThesisCameraOnOrion) {
  const SkyScenario sc = DefaultSkyScenario();
  EXPECT_EQ(sc.camera.width_px, 2592);
  EXPECT_EQ(sc.camera.height_px, 1944);
  EXPECT_DOUBLE_EQ(sc.camera.pitch_m, 2.2e-6);
  EXPECT_DOUBLE_EQ(sc.camera.focal_length_m, 12e-3);
  EXPECT_DOUBLE_EQ(sc.camera.aperture_diameter_m, 6e-3);
  EXPECT_EQ(sc.detector.bayer, detector::BayerPattern::kGRBG);
  EXPECT_EQ(sc.detector.adc_bits, 12);
  EXPECT_NEAR(sc.ra_rad * 180 / M_PI, 83.8, 1e-12);
  EXPECT_EQ(ScenarioHash(sc), ScenarioHash(DefaultSkyScenario()));
}

TEST(Scenario, RejectsMalformedYaml) {
  EXPECT_THAT(ErrorOf("camera: {width_px: 10\nexposure_s: [1"), HasSubstr("bad.yaml: line"));
  EXPECT_THAT(ErrorOf("camera: {width_px: 10\nexposure_s: [1"), HasSubstr("malformed YAML"));
}

TEST(Scenario, RejectsUnknownKeysWithTheirPath) {
  const std::string e = ErrorOf("camera:\n  pitch_mm: 2.2\n");
  EXPECT_THAT(e, HasSubstr("bad.yaml: camera.pitch_mm: unknown key"));
  EXPECT_THAT(e, HasSubstr("pitch_um"));  // lists the keys that are accepted
  EXPECT_THAT(ErrorOf("exposure: 1\n"), HasSubstr("bad.yaml: exposure: unknown key"));
}

TEST(Scenario, RejectsNegativeAndNonFiniteExposure) {
  EXPECT_EQ(ErrorOf("exposure_s: -0.5\n"),
            "bad.yaml: exposure_s: out of range (got -0.5; accepted: (0, 3600])");
  EXPECT_THAT(ErrorOf("exposure_s: 0\n"), HasSubstr("exposure_s: out of range (got 0;"));
  EXPECT_THAT(ErrorOf("exposure_s: .nan\n"), HasSubstr("exposure_s: out of range (got .nan;"));
  EXPECT_THAT(ErrorOf("exposure_s: .inf\n"), HasSubstr("exposure_s: out of range (got .inf;"));
  EXPECT_THAT(ErrorOf("exposure_s: fast\n"), HasSubstr("exposure_s: not a number (got fast;"));
}

TEST(Scenario, RejectsZeroSizeDetector) {
  EXPECT_EQ(ErrorOf("camera:\n  width_px: 0\n"),
            "bad.yaml: camera.width_px: out of range (got 0; accepted: integer in [1, 65536])");
  EXPECT_THAT(ErrorOf("camera:\n  height_px: -3\n"), HasSubstr("camera.height_px: out of range"));
}

TEST(Scenario, RejectsOtherRanges) {
  EXPECT_THAT(ErrorOf("attitude:\n  dec_deg: 91\n"), HasSubstr("attitude.dec_deg: out of range (got 91; accepted: [-90, 90])"));
  EXPECT_THAT(ErrorOf("detector:\n  bayer: GGRB\n"), HasSubstr("detector.bayer: unknown value (got GGRB; accepted: one of GRBG"));
  EXPECT_THAT(ErrorOf("detector:\n  adc_bits: 17\n"), HasSubstr("detector.adc_bits: out of range"));
  EXPECT_THAT(ErrorOf("attitude:\n  quaternion_wxyz: [1, 0, 0, 0.5]\n"), HasSubstr("not a unit quaternion"));
  EXPECT_THAT(ErrorOf("window_px: [2590, 0, 10, 10]\n"), HasSubstr("window_px: window must lie on the detector"));
  EXPECT_THAT(ErrorOf(""), HasSubstr("empty scenario"));
}

// --- The command line -------------------------------------------------------

class StarsimCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::getenv("STARSIM_BINARY")) GTEST_SKIP() << "STARSIM_BINARY not set (run through ctest)";
    dir_ = fs::temp_directory_path() / ("starsim_cli_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs starsim with args; returns the exit status and fills stderr_.
  int Run(const std::string& args) {
    const char* binary = std::getenv("STARSIM_BINARY");
    const std::string cmd = std::string(binary) + " " + args + " > " + (dir_ / "stdout").string() + " 2> " +
                            (dir_ / "stderr").string();
    const int status = std::system(cmd.c_str());
    std::ifstream in(dir_ / "stderr");
    stderr_.assign(std::istreambuf_iterator<char>(in), {});
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  fs::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }

  bool OutputEmpty(const fs::path& out) const { return !fs::exists(out) || fs::is_empty(out); }

  fs::path dir_;
  std::string stderr_;
};

TEST_F(StarsimCommand, MalformedYaml) {
  const auto path = Write("s.yaml", "camera: [1, 2\n");
  EXPECT_EQ(Run("render " + path.string() + " -o " + (dir_ / "out").string()), 2);
  EXPECT_THAT(stderr_, HasSubstr(path.string() + ": line"));
  EXPECT_TRUE(OutputEmpty(dir_ / "out"));
}

TEST_F(StarsimCommand, UnknownKey) {
  const auto path = Write("s.yaml", "detector:\n  read_noise: 3\n");
  EXPECT_EQ(Run("render " + path.string() + " -o " + (dir_ / "out").string()), 2);
  EXPECT_THAT(stderr_, HasSubstr("detector.read_noise: unknown key"));
  EXPECT_TRUE(OutputEmpty(dir_ / "out"));
}

TEST_F(StarsimCommand, NegativeExposure) {
  const auto path = Write("s.yaml", "exposure_s: -1\n");
  EXPECT_EQ(Run("render " + path.string() + " -o " + (dir_ / "out").string()), 2);
  EXPECT_THAT(stderr_, HasSubstr("exposure_s: out of range (got -1; accepted: (0, 3600])"));
  EXPECT_TRUE(OutputEmpty(dir_ / "out"));
}

TEST_F(StarsimCommand, MissingCatalogFile) {
  const auto path = Write("s.yaml", "catalog:\n  source: /nonexistent/hip_main.dat\n  format: hip_main\n");
  EXPECT_EQ(Run("render " + path.string() + " -o " + (dir_ / "out").string()), 2);
  EXPECT_THAT(stderr_, HasSubstr("/nonexistent/hip_main.dat"));
  EXPECT_TRUE(OutputEmpty(dir_ / "out"));
}

TEST_F(StarsimCommand, CorruptCatalogFile) {
  const auto catalog = Write("cat.csv", "hip,ra_deg,dec_deg,v_mag,b_v\n1,12.5,abc,3.0,0.5\n");
  const auto path = Write("s.yaml", "catalog:\n  source: " + catalog.string() + "\n");
  EXPECT_EQ(Run("render " + path.string() + " -o " + (dir_ / "out").string()), 2);
  EXPECT_THAT(stderr_, HasSubstr(catalog.string()));
  EXPECT_THAT(stderr_, HasSubstr("abc"));
  EXPECT_TRUE(OutputEmpty(dir_ / "out"));
}

TEST_F(StarsimCommand, UnwritableOutputFolder) {
  // Tests may run as root, for whom permission bits do not stop a write; a
  // path below a regular file cannot be created by anyone.
  const auto blocker = Write("plain_file", "x");
  EXPECT_EQ(Run("render -o " + (blocker / "out").string()), 2);
  EXPECT_THAT(stderr_, HasSubstr((blocker / "out").string()));
  EXPECT_THAT(stderr_, HasSubstr("output directory"));
}

TEST_F(StarsimCommand, MissingScenarioFileAndBadOverrides) {
  EXPECT_EQ(Run("render " + (dir_ / "nope.yaml").string()), 2);
  EXPECT_THAT(stderr_, HasSubstr("nope.yaml"));
  EXPECT_EQ(Run("render --ra 400 --dec 0 -o " + (dir_ / "out").string()), 2);
  EXPECT_THAT(stderr_, HasSubstr("--ra: out of range (got 400; accepted: [0, 360])"));
  EXPECT_TRUE(OutputEmpty(dir_ / "out"));
}

TEST_F(StarsimCommand, HelpAndAWindowRender) {
  EXPECT_EQ(Run("--help"), 0);
  EXPECT_EQ(Run("render --help"), 0);
  const auto path = Write("s.yaml", "window_px: [1000, 800, 64, 48]\nseed: 3\n");
  EXPECT_EQ(Run("render " + path.string() + " -o " + (dir_ / "out").string()), 0) << stderr_;
  for (const char* f : {"frame_0000.fits", "frame_0000.exr", "frame_0000.png", "frame_0000_preview.png",
                        "frame_0000_truth.csv", "frame_0000_truth.json"}) {
    EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  }
  for (const auto& entry : fs::directory_iterator(dir_ / "out")) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

// --- Detector parameters and calibration-frame commands ----------------------

TEST_F(StarsimCommand, BadDetectorParameterNamesKeyAndRange) {
  for (const auto& [yaml, message] : std::vector<std::pair<std::string, std::string>>{
           {"detector:\n  read_noise_e: -1\n", "detector.read_noise_e: out of range (got -1; accepted: [0, 10000])"},
           {"detector:\n  gain_dn_per_e: 0\n", "detector.gain_dn_per_e: out of range (got 0; accepted: (0, 1000])"},
           {"detector:\n  full_well_e: 0\n", "detector.full_well_e: out of range (got 0; accepted: (0, 10000000])"},
           {"detector:\n  adc_bits: 17\n", "detector.adc_bits: out of range (got 17; accepted: integer in [1, 16])"},
           {"detector:\n  temperature_c: 90\n", "detector.temperature_c: out of range (got 90; accepted: [-30, 70])"},
           {"detector:\n  bayer: RGBW\n", "detector.bayer: unknown value (got RGBW; accepted: one of GRBG, RGGB, GBRG, BGGR, MONO)"}}) {
    const auto path = Write("s.yaml", yaml);
    EXPECT_EQ(Run("render " + path.string() + " -o " + (dir_ / "out").string()), 2) << yaml;
    EXPECT_THAT(stderr_, HasSubstr(path.string() + ": " + message));
    EXPECT_TRUE(OutputEmpty(dir_ / "out"));
  }
}

TEST_F(StarsimCommand, DarkFramesOutsideTheTemperatureRangeAreRefused) {
  EXPECT_EQ(Run("frames dark -o " + (dir_ / "out").string() + " --temperature-c 85 --count 1 --window 0 0 8 8"), 2);
  EXPECT_THAT(stderr_, HasSubstr("temperature_c: outside the detector model's validity (got 85; accepted: [-30, 70] °C)"));
  EXPECT_TRUE(OutputEmpty(dir_ / "out"));
}

TEST_F(StarsimCommand, FramesThenPhotonTransferFromFits) {
  const std::string out = (dir_ / "frames").string(), win = " --window 1200 900 64 64";
  for (const char* t : {"0.1", "0.5", "1", "2"}) {
    ASSERT_EQ(Run(std::string("frames dark -o ") + out + " --count 2 --exposure-s " + t + win), 0) << stderr_;
  }
  for (int level = 1; level <= 10; ++level) {
    ASSERT_EQ(Run("frames flat -o " + out + " --count 2 --exposure-s 0.1 --rate-e-per-s " +
                  std::to_string(level * 11000) + " --first-frame " + std::to_string(100 * level) + win),
              0)
        << stderr_;
  }
  ASSERT_EQ(Run("ptc " + out + " -o " + (dir_ / "report").string()), 0) << stderr_;
  for (const char* f : {"ptc.png", "ptc.csv", "ptc.json"}) EXPECT_TRUE(fs::exists(dir_ / "report" / f)) << f;
  // A directory with only darks: a clear message, no report.
  const std::string darks_only = (dir_ / "darks").string();
  ASSERT_EQ(Run("frames dark -o " + darks_only + " --count 2" + win), 0);
  EXPECT_EQ(Run("ptc " + darks_only + " -o " + (dir_ / "report2").string()), 2);
  EXPECT_THAT(stderr_, HasSubstr("flat frames: none found"));
  EXPECT_FALSE(fs::exists(dir_ / "report2" / "ptc.json"));
}

}  // namespace
}  // namespace starsim::scenarios
