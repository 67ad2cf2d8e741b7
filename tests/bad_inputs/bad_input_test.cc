// The catalogue of bad inputs (tests/bad_inputs/cases.yaml, issue 12): every
// case runs the starsim binary on one bad input and must exit with the exact
// status, print the exact message, and leave the directory as it found it (no
// new or changed file, no *.tmp-* file, any new directory empty).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace {

namespace fs = std::filesystem;

struct BadInputCase {
  std::string name;
  std::string args;       // after the binary; {dir}, {file}, {src} are replaced
  std::string file_name;  // of {file}, relative to {dir}
  bool has_file = false;
  std::string file_body;  // from `file` (text) or `file_hex` (bytes)
  std::string setup;      // sh command run first (must exit 0); {bin} is the binary
  int status = 2;
  std::string stderr_text;  // must appear in stderr (after replacement)
  std::string known_bug;    // non-empty: skipped, with this reason
};

std::string FromHex(const std::string& hex) {
  std::string bytes;
  for (size_t i = 0; i + 1 < hex.size(); i += 2) bytes.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return bytes;
}

std::vector<BadInputCase> LoadCases() {
  std::vector<BadInputCase> cases;
  const YAML::Node root = YAML::LoadFile(STARSIM_BAD_INPUTS_FILE);
  for (const YAML::Node& n : root) {
    BadInputCase c;
    c.name = n["name"].as<std::string>();
    c.args = n["args"].as<std::string>();
    c.file_name = n["file_name"] ? n["file_name"].as<std::string>() : "input.yaml";
    if (n["file"]) c.has_file = true, c.file_body = n["file"].as<std::string>();
    if (n["file_hex"]) c.has_file = true, c.file_body = FromHex(n["file_hex"].as<std::string>());
    if (n["setup"]) c.setup = n["setup"].as<std::string>();
    c.status = n["status"].as<int>();
    c.stderr_text = n["stderr"].as<std::string>();
    if (n["known_bug"]) c.known_bug = n["known_bug"].as<std::string>();
    cases.push_back(c);
  }
  return cases;
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Every regular file under dir with its bytes, and every directory.
struct Tree {
  std::map<std::string, std::string> files;
  std::set<std::string> dirs;
};

Tree Snapshot(const fs::path& dir) {
  Tree t;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_directory()) t.dirs.insert(e.path().string());
    else t.files[e.path().string()] = ReadAll(e.path());
  }
  return t;
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size()) s.replace(pos, from.size(), to);
  return s;
}

void PrintTo(const BadInputCase& c, std::ostream* os) { *os << c.name; }

class BadInput : public ::testing::TestWithParam<BadInputCase> {};

TEST_P(BadInput, ExitsWithItsMessageAndLeavesNoFile) {
  const BadInputCase& c = GetParam();
  if (!c.known_bug.empty()) GTEST_SKIP() << "known bug: " << c.known_bug;
  const char* binary = std::getenv("STARSIM_BINARY");
  const char* source = std::getenv("STARSIM_SOURCE_DIR");
  if (!binary || !source) GTEST_SKIP() << "STARSIM_BINARY / STARSIM_SOURCE_DIR not set (run through ctest)";
  const fs::path base = fs::temp_directory_path() / ("starsim_bad_" + std::to_string(::getpid()) + "_" + c.name);
  const fs::path dir = base / "d", io = base / "io";
  fs::remove_all(base);
  fs::create_directories(dir);
  fs::create_directories(io);
  const auto sub = [&](std::string s) {
    s = Replace(s, "{file}", (dir / c.file_name).string());
    s = Replace(s, "{dir}", dir.string());
    s = Replace(s, "{src}", source);
    return Replace(s, "{bin}", binary);
  };
  if (c.has_file) {
    fs::create_directories((dir / c.file_name).parent_path());
    std::ofstream(dir / c.file_name, std::ios::binary) << sub(c.file_body);
  }
  if (!c.setup.empty()) {
    ASSERT_EQ(std::system(sub(c.setup).c_str()), 0) << "setup failed: " << sub(c.setup);
  }
  const Tree before = Snapshot(dir);
  // exec: the shell becomes starsim, so a crash shows as a signal.
  const std::string cmd = "exec " + std::string(binary) + " " + sub(c.args) + " > " + (io / "stdout").string() + " 2> " +
                          (io / "stderr").string();
  const int raw = std::system(cmd.c_str());
  const std::string err = ReadAll(io / "stderr");
  ASSERT_FALSE(WIFSIGNALED(raw)) << "crashed with signal " << WTERMSIG(raw) << ": " << cmd << "\n" << err;
  EXPECT_EQ(WEXITSTATUS(raw), c.status) << cmd << "\n" << err;
  EXPECT_NE(err.find(sub(c.stderr_text)), std::string::npos)
      << "expected in stderr: " << sub(c.stderr_text) << "\ngot: " << err;
  const Tree after = Snapshot(dir);
  for (const auto& [path, bytes] : after.files) {
    EXPECT_EQ(path.find(".tmp-"), std::string::npos) << "temporary file left behind: " << path;
    const auto old = before.files.find(path);
    if (old == before.files.end()) {
      ADD_FAILURE() << "output file left behind: " << path;
    } else {
      EXPECT_TRUE(old->second == bytes) << "file changed: " << path;
    }
  }
  for (const auto& [path, bytes] : before.files) EXPECT_TRUE(after.files.count(path)) << "file removed: " << path;
  for (const auto& d : after.dirs) {
    if (!before.dirs.count(d)) {
      EXPECT_TRUE(fs::is_empty(d)) << "new directory not empty: " << d;
    }
  }
  fs::remove_all(base);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(LoadCases()),
                         [](const ::testing::TestParamInfo<BadInputCase>& p) { return p.param.name; });

TEST(BadInputCatalogue, HoldsAtLeastOneHundredCases) { EXPECT_GE(LoadCases().size(), 100u); }

}  // namespace
