// The simulated detector calibration end to end (scenarios/
// detector_calibration.h): parsing with errors that name file and key, the
// truth metrics against their statistical floors, determinism across thread
// counts, and `starsim run` / `starsim calibrate detector` on the command line.
#include "scenarios/detector_calibration.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"

namespace starsim::scenarios {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A small calibration: a 192 px window, 24 darks, 12 positions of 2 flats.
const char kSmall[] = R"(kind: detector-calibration
seed: 11
sky:
  window_px: [1200, 880, 192, 192]
  detector: {prnu_fraction: 0.01}
calibration: {dark_frames: 24, positions: 12, frames_per_position: 2}
evaluation: {check_frames: 4, star_frames: 1}
sweep: {enabled: true, size_px: 96, positions: [6], frames_per_position: [1], window_px: [9], outlier_p: [1000]}
)";

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseDetectorCalibrationScenario(yaml, "cal.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("starsim_detcal_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(DetectorCalibrationScenario, EmbeddedDefaultParsesWithTheThesisValues) {
  const DetectorCalibrationScenario sc = DefaultDetectorCalibrationScenario();
  EXPECT_EQ(sc.dark_frames, 100);
  EXPECT_EQ(sc.positions, 56);
  EXPECT_EQ(sc.fpn.window_px, 19);
  EXPECT_DOUBLE_EQ(sc.sky.detector.prnu_fraction, 0.01);
  EXPECT_EQ(sc.sky.camera.width_px, 2592);  // the default sky scenario underneath
}

TEST(DetectorCalibrationScenario, BadInputNamesFileKeyAndRange) {
  EXPECT_THAT(ErrorOf("kind: sky\n"), HasSubstr("kind"));
  EXPECT_THAT(ErrorOf("kind: detector-calibration\ncalibration: {window_px: 18}\n"),
              AllOf(HasSubstr("cal.yaml: calibration.window_px: must be odd"), HasSubstr("got 18")));
  EXPECT_THAT(ErrorOf("kind: detector-calibration\ncalibration: {positons: 5}\n"),
              AllOf(HasSubstr("calibration.positons: unknown key"), HasSubstr("positions")));
  EXPECT_THAT(ErrorOf("kind: detector-calibration\ncalibration: {positions: 1}\n"), HasSubstr("calibration.positions: out of range"));
  EXPECT_THAT(ErrorOf("kind: detector-calibration\ncalibration: {card: {level_fraction: 1.5}}\n"),
              HasSubstr("calibration.card.level_fraction: out of range"));
  EXPECT_THAT(ErrorOf("kind: detector-calibration\nsweep: {window_px: [9, 10]}\n"), HasSubstr("sweep.window_px[1]: must be odd"));
  EXPECT_THAT(ErrorOf("kind: detector-calibration\nsweep: {outlier_p: 3}\n"), HasSubstr("sweep.outlier_p: not a list"));
  EXPECT_THAT(ErrorOf("kind: detector-calibration\nsky: {detector: {prnu_fraction: -1}}\n"),
              AllOf(HasSubstr("cal.yaml (sky)"), HasSubstr("prnu_fraction")));
  EXPECT_THAT(ErrorOf("kind: detector-calibration\nsky: {kind: sky}\n"), HasSubstr("sky.kind"));
  EXPECT_THAT(ErrorOf("kind: detector-calibration\nevaluaton: {}\n"), HasSubstr("evaluaton: unknown key"));
}

// The truth metrics against their floors: the gain map within 1.5× of the
// statistical floor (acceptance 1; here ~0.2% statistical spread over 29k
// pixels, so it also must not beat the floor), the dark reference within
// 1.2× of σ_t/√n_dark (acceptance 2), and every colour smoother after the
// correction (acceptance 3). The same output on 1 and 2 threads.
TEST(DetectorCalibrationRun, MeetsItsFloorsAndIsTheSameOnAnyThreadCount) {
  DetectorCalibrationScenario sc = ParseDetectorCalibrationScenario(kSmall, "small.yaml");
  const fs::path one = TempDir("one"), two = TempDir("two");
  sc.threads = sc.sky.threads = 1;
  const nlohmann::json j = RunDetectorCalibration(sc, one, nullptr);
  sc.threads = sc.sky.threads = 2;
  RunDetectorCalibration(sc, two, nullptr);
  const double k_ratio = j["truth"]["k_over_floor"], dark_ratio = j["truth"]["dark_over_floor"];
  EXPECT_LT(k_ratio, 1.5);
  EXPECT_GT(k_ratio, 0.95);
  EXPECT_LT(dark_ratio, 1.2);
  EXPECT_GT(dark_ratio, 0.9);
  for (const char* c : {"R", "G", "B"}) {
    EXPECT_LT(j["window_variation"][c]["corrected_mean_dn"].get<double>(), j["window_variation"][c]["uncorrected_mean_dn"].get<double>()) << c;
    EXPECT_LT(j["check_flat"][c]["fixed_pattern_after_dn"].get<double>(), 0.7 * j["check_flat"][c]["fixed_pattern_before_dn"].get<double>()) << c;
  }
  EXPECT_GT(j["illumination_check"]["median_illumination_change"].get<double>(), 0.05);
  for (const char* f : {"calibration.bin", "calibration.json", "table_3_1.csv", "table_3_1.md", "fig_3_3.png", "faint_stars.csv",
                        "faint_stars.png", "sweep.csv"}) {
    EXPECT_TRUE(fs::exists(one / f)) << f;
  }
  EXPECT_EQ(ReadAll(one / "calibration.bin"), ReadAll(two / "calibration.bin"));
  EXPECT_EQ(ReadAll(one / "sweep.csv"), ReadAll(two / "sweep.csv"));
  EXPECT_EQ(ReadAll(one / "faint_stars.csv"), ReadAll(two / "faint_stars.csv"));
  for (const auto& e : fs::directory_iterator(one)) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
  fs::remove_all(one), fs::remove_all(two);
}

// --- The command line -------------------------------------------------------

int RunStarsim(const std::string& args, std::string* err) {
  const char* binary = std::getenv("STARSIM_BINARY");
  const fs::path e = TempDir("stderr");
  const int status = std::system((std::string(binary) + " " + args + " > /dev/null 2> " + e.string()).c_str());
  *err = ReadAll(e);
  fs::remove(e);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(DetectorCalibrationCommand, RunAndCalibrateOnWrittenFrames) {
  if (!std::getenv("STARSIM_BINARY")) GTEST_SKIP() << "STARSIM_BINARY not set (run through ctest)";
  const fs::path dir = TempDir("cli");
  fs::create_directories(dir);
  std::string yaml = kSmall;
  std::ofstream(dir / "cal.yaml") << yaml.insert(yaml.find("evaluation"), "calibration_unused: 1\n");
  std::string err;
  // An unknown key: exit 2, the file and key named, nothing written.
  EXPECT_EQ(RunStarsim("run " + (dir / "cal.yaml").string() + " -o " + (dir / "bad").string(), &err), 2);
  EXPECT_THAT(err, HasSubstr("calibration_unused: unknown key"));
  EXPECT_FALSE(fs::exists(dir / "bad" / "calibration.json"));
  // The simulated run writing its frames, then the same calibration from them.
  yaml = kSmall;
  yaml.replace(yaml.find("frames_per_position: 2}"), 23, "frames_per_position: 2, write_frames: true}");
  yaml.replace(yaml.find("star_frames: 1"), 14, "star_frames: 0");
  yaml.replace(yaml.find("enabled: true"), 13, "enabled: false");
  std::ofstream(dir / "cal.yaml", std::ios::trunc) << yaml;
  ASSERT_EQ(RunStarsim("run " + (dir / "cal.yaml").string() + " -o " + (dir / "sim").string(), &err), 0) << err;
  ASSERT_EQ(RunStarsim("calibrate detector --darks " + (dir / "sim" / "darks").string() + " --flats " + (dir / "sim" / "flats").string() +
                    " -o " + (dir / "files").string(), &err), 0) << err;
  // Same frames, same algorithm: the same compact calibration.
  EXPECT_EQ(ReadAll(dir / "sim" / "calibration.bin"), ReadAll(dir / "files" / "calibration.bin"));
  // Flats given as darks are not dark; a missing directory is named.
  EXPECT_EQ(RunStarsim("calibrate detector --darks " + (dir / "sim" / "flats").string() + " --flats " + (dir / "sim" / "flats").string() +
                    " -o " + (dir / "bad2").string(), &err), 2);
  EXPECT_THAT(err, HasSubstr("not dark"));
  EXPECT_EQ(RunStarsim("calibrate detector --darks " + (dir / "nope").string() + " --flats " + (dir / "sim" / "flats").string(), &err), 2);
  EXPECT_THAT(err, HasSubstr("nope"));
  EXPECT_FALSE(fs::exists(dir / "bad2" / "calibration.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace starsim::scenarios
