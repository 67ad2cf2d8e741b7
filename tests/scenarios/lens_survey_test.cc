// The lens-survey scenario end to end (scenarios/lens_survey.h): YAML errors
// name the key and range; a reduced survey writes its report, maps and
// frames; its σx, σy, ρxy show the astigmatic saddles of Figs 4.6–4.8;
// `starsim calibrate lens` runs on the written frames and counts a missing
// angle record; bad input exits 2 with no report.
#include "scenarios/lens_survey.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace starsim::scenarios {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseLensSurveyScenario(yaml, "t.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LensSurveyScenario, DefaultsMatchTheShippedFile) {
  const char* src = std::getenv("STARSIM_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  const std::string path = std::string(src) + "/scenarios/lens-survey.yaml";
  const LensSurveyScenario file = ParseLensSurveyScenario(ReadFileToString(path), path);
  const LensSurveyScenario empty = ParseLensSurveyScenario("kind: lens-survey\n", "t.yaml");
  EXPECT_EQ(file.rig.rings * file.rig.rolls, 756);
  const calib::LensParams a = TruthOfRig(file.rig), b = TruthOfRig(empty.rig);
  for (int i = 0; i < calib::kLensParamCount; ++i) {
    EXPECT_NEAR(a[i], b[i], 1e-12 * std::fabs(b[i])) << calib::LensParamName(i);
    EXPECT_NEAR(file.fit.initial[i], empty.fit.initial[i], 1e-18) << calib::LensParamName(i);
  }
  EXPECT_DOUBLE_EQ(file.rig.source_green_e, empty.rig.source_green_e);
}

TEST(LensSurveyScenario, BadValuesNameTheKey) {
  EXPECT_NE(ErrorOf("kind: lens-survey\nlens: {w222_um: 9}\n").find("lens.w222_um"), std::string::npos);
  EXPECT_NE(ErrorOf("kind: lens-survey\nscan: {rings: 0}\n").find("scan.rings"), std::string::npos);
  EXPECT_NE(ErrorOf("kind: lens-survey\nfit: {fixed: [W999]}\n").find("fit.fixed[0]"), std::string::npos);
  EXPECT_NE(ErrorOf("kind: lens-survey\nlenz: {}\n").find("lenz"), std::string::npos);
  EXPECT_NE(ErrorOf("kind: lens-survey\nrig: {samples_per_pixel: 2}\n").find("rig.samples_per_pixel"), std::string::npos);
  EXPECT_NE(ErrorOf("kind: lens-survey\nscan: {off_axis_min_deg: 5, off_axis_max_deg: 2}\n").find("scan.off_axis_max_deg"),
            std::string::npos);
}

int RunCli(const std::string& args, std::string* output = nullptr) {
  const char* bin = std::getenv("STARSIM_BINARY");
  if (!bin) return -1;
  const std::string log = ::testing::TempDir() + "/lens_cli.log";
  const int rc = std::system((std::string(bin) + " " + args + " > " + log + " 2>&1").c_str());
  if (output) *output = ReadFileToString(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// A reduced survey (5 rings × 12 rolls to 13°) through `starsim run`, then
// `starsim calibrate lens` on its frames with one angle record removed.
TEST(LensSurveyScenario, RunAndCalibrateFromFrames) {
  const std::string dir = ::testing::TempDir() + "/lens_survey_e2e";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string yaml = dir + "/s.yaml";
  std::ofstream(yaml) << "kind: lens-survey\nthreads: 2\nscan: {rings: 5, rolls: 12, off_axis_max_deg: 13}\n"
                         "output: {frames: true}\n";
  std::string out;
  ASSERT_EQ(RunCli("run " + yaml + " -o " + dir + "/run", &out), 0) << out;
  for (const char* f : {"report.md", "recovered.csv", "survey.csv", "psf_lut.csv", "survey_sigma_x.png", "survey_sigma_y.png",
                        "survey_rho_xy.png", "residuals.png", "angles.csv", "frames/lens_0000.fits"}) {
    EXPECT_TRUE(fs::exists(dir + "/run/" + f)) << f;
  }
  const std::string report = ReadFileToString(dir + "/run/report.md");
  EXPECT_NE(report.find("## Acceptance (issue 9)"), std::string::npos) << report;
  EXPECT_NE(report.find("| W222 | um | 0.20000 |"), std::string::npos) << report;
  // Drop the record of lens_0001 and add one for a frame that does not exist.
  std::istringstream in(ReadFileToString(dir + "/run/angles.csv"));
  std::string line, angles;
  while (std::getline(in, line)) if (line.rfind("lens_0001,", 0) != 0) angles += line + "\n";
  angles += "lens_9999,0,1,0\n";
  WriteTextAtomically(dir + "/angles.csv", angles);
  ASSERT_EQ(RunCli("calibrate lens --frames " + dir + "/run/frames --angles " + dir + "/angles.csv -o " + dir + "/cal --threads 2", &out), 0)
      << out;
  EXPECT_NE(out.find("1 angle record(s) without a frame"), std::string::npos) << out;
  const std::string cal = ReadFileToString(dir + "/cal/report.md");
  EXPECT_NE(cal.find("| missing-angles | 1 |"), std::string::npos) << cal;
  const std::string survey = ReadFileToString(dir + "/cal/survey.csv");
  EXPECT_NE(survey.find("lens_0001,missing-angles"), std::string::npos);
  // Bad input: exit 2, a message naming the file and line, no report.
  WriteTextAtomically(dir + "/bad.csv", "lens_0000,0,abc,0\n");
  ASSERT_EQ(RunCli("calibrate lens --frames " + dir + "/run/frames --angles " + dir + "/bad.csv -o " + dir + "/bad", &out), 2);
  EXPECT_NE(out.find("bad.csv: line 1"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/bad/report.md"));
  std::ofstream(dir + "/bad.yaml") << "kind: lens-survey\nsource: {green_electrons: -1}\n";
  ASSERT_EQ(RunCli("run " + dir + "/bad.yaml -o " + dir + "/bad2", &out), 2);
  EXPECT_NE(out.find("source.green_electrons"), std::string::npos) << out;
}

// Figs 4.6–4.8: astigmatism (W222 > 0 with the detector inside focus)
// stretches each PSF radially, so σx − σy follows x² − y² and ρxy follows
// x y about the axis — the saddles. Correlation > 0.8 over the ok images.
TEST(LensSurveyScenario, MapsShowTheAstigmaticSaddles) {
  LensSurveyScenario sc = ParseLensSurveyScenario("kind: lens-survey\nscan: {rings: 6, rolls: 16, off_axis_max_deg: 13}\n", "t.yaml");
  sc.rig.threads = 2;
  const sim::LensRig rig(sc.rig);
  const auto images = rig.RenderAll();
  std::vector<double> a, b, c, d;
  for (const auto& img : images) {
    const calib::SurveyRecord r = calib::MeasurePsf(img.frame, img.name, calib::PlatformAngles{}, sc.survey);
    if (r.status != calib::SurveyStatus::kOk) continue;
    const double x = r.fit.x_px - 1296, y = r.fit.y_px - 972;
    a.push_back(r.fit.shape.sigma_x_px - r.fit.shape.sigma_y_px), b.push_back(x * x - y * y);
    c.push_back(r.fit.shape.rho), d.push_back(x * y);
  }
  auto corr = [](const std::vector<double>& u, const std::vector<double>& v) {
    double mu = 0, mv = 0;
    for (size_t i = 0; i < u.size(); ++i) mu += u[i], mv += v[i];
    mu /= static_cast<double>(u.size()), mv /= static_cast<double>(v.size());
    double suv = 0, suu = 0, svv = 0;
    for (size_t i = 0; i < u.size(); ++i) suv += (u[i] - mu) * (v[i] - mv), suu += (u[i] - mu) * (u[i] - mu), svv += (v[i] - mv) * (v[i] - mv);
    return suv / std::sqrt(suu * svv);
  };
  ASSERT_GT(a.size(), 60u);
  std::printf("corr(sx - sy, x^2 - y^2) = %.3f, corr(rho, x y) = %.3f over %zu images\n", corr(a, b), corr(c, d), a.size());
  EXPECT_GT(corr(a, b), 0.8);
  EXPECT_GT(corr(c, d), 0.8);
}

}  // namespace
}  // namespace starsim::scenarios
