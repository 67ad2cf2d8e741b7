#include "scenarios/scenario.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <set>

#include <yaml-cpp/yaml.h>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace starsim::scenarios {

extern const char kDefaultSkyScenarioYaml[];

namespace {

constexpr double kRadPerDeg = M_PI / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Reads one mapping, tracking which keys were used so unknown ones can be
// rejected with their full path.
class Section {
 public:
  Section(const YAML::Node& node, std::string path, const std::string& file)
      : node_(node), path_(std::move(path)), file_(file) {
    if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) throw InputError(file_, path_.empty() ? "<top>" : path_, "must be a mapping");
  }

  bool Has(const std::string& key) const { return Get(key).IsDefined(); }

  double Number(const std::string& key, double fallback, double min, double max,
                bool min_open = false) {
    const YAML::Node v = Get(key);
    if (!v) return fallback;
    double x;
    if (!v.IsScalar() || !YAML::convert<double>::decode(v, x)) {
      throw InputError(file_, Path(key), "not a number", Scalar(v), Range(min, max, min_open));
    }
    if (!std::isfinite(x) || x < min || x > max || (min_open && x == min)) {
      throw InputError(file_, Path(key), "out of range", Scalar(v), Range(min, max, min_open));
    }
    return x;
  }

  int64_t Integer(const std::string& key, int64_t fallback, int64_t min, int64_t max) {
    const YAML::Node v = Get(key);
    if (!v) return fallback;
    long long x;
    if (!v.IsScalar() || !YAML::convert<long long>::decode(v, x)) {
      throw InputError(file_, Path(key), "not an integer", Scalar(v),
                       "integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    if (x < min || x > max) {
      throw InputError(file_, Path(key), "out of range", Scalar(v),
                       "integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    return x;
  }

  std::string Choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices) {
    const YAML::Node v = Get(key);
    if (!v) return fallback;
    const std::string s = v.IsScalar() ? v.Scalar() : "<not a scalar>";
    for (const auto& c : choices) if (s == c) return s;
    std::string accepted;
    for (const auto& c : choices) accepted += (accepted.empty() ? "" : ", ") + c;
    throw InputError(file_, Path(key), "unknown value", s, "one of " + accepted);
  }

  std::string String(const std::string& key, const std::string& fallback) {
    const YAML::Node v = Get(key);
    if (!v) return fallback;
    if (!v.IsScalar() || v.Scalar().empty()) throw InputError(file_, Path(key), "must be a non-empty string");
    return v.Scalar();
  }

  std::vector<double> NumberList(const std::string& key, size_t count, double min, double max) {
    const YAML::Node v = Get(key);
    if (!v) return {};
    if (!v.IsSequence() || v.size() != count) {
      throw InputError(file_, Path(key), "must be a list of " + std::to_string(count) + " numbers");
    }
    std::vector<double> out;
    for (size_t i = 0; i < count; ++i) {
      double x;
      if (!v[i].IsScalar() || !YAML::convert<double>::decode(v[i], x) || !std::isfinite(x) || x < min || x > max) {
        throw InputError(file_, Path(key) + "[" + std::to_string(i) + "]", "out of range or not a number",
                         v[i].IsScalar() ? v[i].Scalar() : "<not a scalar>", Range(min, max, false));
      }
      out.push_back(x);
    }
    return out;
  }

  std::vector<std::string> StringList(const std::string& key, const std::vector<std::string>& choices) {
    const YAML::Node v = Get(key);
    if (!v) return {};
    if (!v.IsSequence()) throw InputError(file_, Path(key), "must be a list");
    std::vector<std::string> out;
    std::string accepted;
    for (const auto& c : choices) accepted += (accepted.empty() ? "" : ", ") + c;
    for (size_t i = 0; i < v.size(); ++i) {
      const std::string s = v[i].IsScalar() ? v[i].Scalar() : "<not a scalar>";
      bool ok = false;
      for (const auto& c : choices) ok |= (s == c);
      if (!ok) throw InputError(file_, Path(key) + "[" + std::to_string(i) + "]", "unknown value", s, "one of " + accepted);
      out.push_back(s);
    }
    return out;
  }

  const std::string& file() const { return file_; }

  Section Child(const std::string& key) {
    return Section(Get(key), Path(key), file_);
  }

  // Throws for any key never read.
  void RejectUnknown(const std::vector<std::string>& allowed) const {
    if (!node_.IsDefined() || !node_.IsMap()) return;
    std::set<std::string> ok(allowed.begin(), allowed.end());
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (!ok.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw InputError(file_, Path(key), "unknown key", key, "keys here: " + list);
      }
    }
  }

 private:
  // The value at key, or an undefined node when the key is absent or null
  // (reads through a const node: yaml-cpp's non-const operator[] inserts).
  YAML::Node Get(const std::string& key) const {
    const YAML::Node& node = node_;
    if (!node.IsDefined() || !node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node v = node[key];
    if (!v.IsDefined() || v.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
    return v;
  }
  std::string Path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  static std::string Scalar(const YAML::Node& v) { return v.IsScalar() ? v.Scalar() : "<not a scalar>"; }
  static std::string Range(double min, double max, bool min_open) {
    return std::string(min_open ? "(" : "[") + FormatValue(min) + ", " + FormatValue(max) + "]";
  }

  YAML::Node node_;
  std::string path_;
  const std::string& file_;
};

void ParseCamera(Section s, optics::CameraParams* c) {
  c->width_px = static_cast<int>(s.Integer("width_px", c->width_px, 1, 65536));
  c->height_px = static_cast<int>(s.Integer("height_px", c->height_px, 1, 65536));
  c->pitch_m = 1e-6 * s.Number("pitch_um", c->pitch_m * 1e6, 0.1, 100.0);
  c->focal_length_m = 1e-3 * s.Number("focal_length_mm", c->focal_length_m * 1e3, 0.5, 10000.0);
  c->aperture_diameter_m = 1e-3 * s.Number("aperture_mm", c->aperture_diameter_m * 1e3, 0.01, 5000.0);
  c->optics_transmission = s.Number("transmission", c->optics_transmission, 0.0, 1.0, true);
  const auto pp = s.NumberList("principal_point_px", 2, -1e5, 1e5);
  if (!pp.empty()) {
    c->principal_x_px = pp[0];
    c->principal_y_px = pp[1];
  }
  Section d = s.Child("distortion");
  const std::string model = d.Choice("model", "none", {"none", "thesis_radial", "brown_conrady"});
  auto& dp = c->distortion;
  dp.model = model == "none" ? optics::DistortionModel::kNone
             : model == "thesis_radial" ? optics::DistortionModel::kThesisRadial
                                        : optics::DistortionModel::kBrownConrady;
  dp.k = d.Number("k", 0.0, -1.0, 1.0);
  dp.k1 = d.Number("k1", 0.0, -1.0, 1.0);
  dp.k2 = d.Number("k2", 0.0, -10.0, 10.0);
  dp.k3 = d.Number("k3", 0.0, -100.0, 100.0);
  dp.p1 = d.Number("p1", 0.0, -0.1, 0.1);
  dp.p2 = d.Number("p2", 0.0, -0.1, 0.1);
  const auto center = d.NumberList("center_px", 2, -1e5, 1e5);
  if (!center.empty()) {
    dp.center_x_px = center[0];
    dp.center_y_px = center[1];
  }
  d.RejectUnknown({"model", "k", "k1", "k2", "k3", "p1", "p2", "center_px"});
  s.RejectUnknown({"width_px", "height_px", "pitch_um", "focal_length_mm", "aperture_mm", "transmission",
                   "principal_point_px", "distortion"});
}

void ParsePsf(Section s, PsfSpec* p) {
  s.Choice("model", "gaussian", {"gaussian"});
  p->defocus_m = 1e-6 * s.Number("defocus_um", p->defocus_m * 1e6, -2000.0, 2000.0);
  p->extra_sigma_px = s.Number("extra_sigma_px", 0.0, 0.0, 50.0);
  p->sigma_px = s.Number("sigma_px", 0.0, 0.0, 50.0);
  p->sigma_x_px = s.Number("sigma_x_px", 0.0, 0.0, 50.0);
  p->sigma_y_px = s.Number("sigma_y_px", 0.0, 0.0, 50.0);
  p->rho = s.Number("rho", 0.0, -0.95, 0.95);
  s.RejectUnknown({"model", "defocus_um", "extra_sigma_px", "sigma_px", "sigma_x_px", "sigma_y_px", "rho"});
}

void ParseDetector(Section s, detector::DetectorParams* d) {
  const std::string bayer = s.Choice("bayer", "GRBG", {"GRBG", "RGGB", "GBRG", "BGGR", "MONO"});
  d->bayer = *detector::ParseBayerPattern(bayer);
  d->adc_bits = static_cast<int>(s.Integer("adc_bits", d->adc_bits, 1, 16));
  d->gain_dn_per_e = s.Number("gain_dn_per_e", d->gain_dn_per_e, 0.0, 1000.0, true);
  d->full_well_e = s.Number("full_well_e", d->full_well_e, 1.0, 1e7);
  d->black_level_dn = s.Number("black_level_dn", d->black_level_dn, 0.0, 65535.0);
  d->read_noise_e = s.Number("read_noise_e", d->read_noise_e, 0.0, 1e4);
  d->dark_current_e_per_s = s.Number("dark_current_e_per_s", d->dark_current_e_per_s, 0.0, 1e7);
  d->temperature_c = s.Number("temperature_c", d->temperature_c, -100.0, 150.0);
  s.RejectUnknown({"bayer", "adc_bits", "gain_dn_per_e", "full_well_e", "black_level_dn", "read_noise_e",
                   "dark_current_e_per_s", "temperature_c"});
}

void ParseOutput(Section s, OutputSpec* o) {
  o->prefix = s.String("prefix", o->prefix);
  if (o->prefix.find('/') != std::string::npos) {
    throw InputError(s.file(), "output.prefix", "must not contain '/'", o->prefix, "a file-name prefix");
  }
  if (s.Has("formats")) {
    const auto formats = s.StringList("formats", {"fits", "exr", "png16", "preview", "truth"});
    o->fits = o->exr = o->png16 = o->preview = o->truth = false;
    for (const auto& f : formats) {
      if (f == "fits") o->fits = true;
      if (f == "exr") o->exr = true;
      if (f == "png16") o->png16 = true;
      if (f == "preview") o->preview = true;
      if (f == "truth") o->truth = true;
    }
  }
  o->preview_markers = s.Choice("preview_markers", "true", {"true", "false"}) == "true";
  s.RejectUnknown({"prefix", "formats", "preview_markers"});
}

}  // namespace

SkyScenario ParseSkyScenario(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source_name, "line " + std::to_string(e.mark.line + 1), "malformed YAML: " + e.msg);
  }
  if (!root || root.IsNull()) throw InputError(source_name, "<top>", "empty scenario");
  SkyScenario sc;
  sc.source_name = source_name;
  Section top(root, "", source_name);
  top.Choice("kind", "sky", {"sky"});
  sc.seed = static_cast<uint64_t>(top.Integer("seed", 1, 0, std::numeric_limits<int64_t>::max()));
  sc.frames = static_cast<int>(top.Integer("frames", 1, 1, 1000000));
  sc.threads = static_cast<int>(top.Integer("threads", 0, 0, 1024));
  sc.exposure_s = top.Number("exposure_s", sc.exposure_s, 0.0, 3600.0, true);
  sc.sky_background_vmag_per_arcsec2 = top.Number("sky_background_vmag_per_arcsec2", 22.0, 0.0, 99.0);
  if (sc.sky_background_vmag_per_arcsec2 >= 99.0) sc.sky_background_vmag_per_arcsec2 = kInf;

  Section cat = top.Child("catalog");
  sc.catalog_source = cat.String("source", "embedded");
  const std::string format = cat.Choice("format", "starsim-csv", {"starsim-csv", "hip_main", "bsc5"});
  sc.catalog_format = *sim::ParseCatalogFormat(format);
  sc.catalog_mag_limit = cat.Number("mag_limit", 8.0, -2.0, 30.0);
  cat.RejectUnknown({"source", "format", "mag_limit"});

  Section att = top.Child("attitude");
  if (att.Has("quaternion_wxyz")) {
    if (att.Has("ra_deg") || att.Has("dec_deg") || att.Has("roll_deg")) {
      throw InputError(source_name, "attitude", "give either quaternion_wxyz or ra_deg/dec_deg/roll_deg, not both");
    }
    const auto q = att.NumberList("quaternion_wxyz", 4, -1.0, 1.0);
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::fabs(norm - 1.0) > 1e-6) {
      throw InputError(source_name, "attitude.quaternion_wxyz", "not a unit quaternion", FormatValue(norm) + " (norm)",
                       "norm within 1e-6 of 1");
    }
    sc.quaternion_wxyz = std::array<double, 4>{q[0], q[1], q[2], q[3]};
  } else {
    sc.ra_rad = kRadPerDeg * att.Number("ra_deg", 0.0, 0.0, 360.0);
    sc.dec_rad = kRadPerDeg * att.Number("dec_deg", 0.0, -90.0, 90.0);
    sc.roll_rad = kRadPerDeg * att.Number("roll_deg", 0.0, -360.0, 360.0);
  }
  att.RejectUnknown({"ra_deg", "dec_deg", "roll_deg", "quaternion_wxyz"});

  ParseCamera(top.Child("camera"), &sc.camera);
  ParsePsf(top.Child("psf"), &sc.psf);
  ParseDetector(top.Child("detector"), &sc.detector);
  ParseOutput(top.Child("output"), &sc.output);

  const auto window = top.NumberList("window_px", 4, 0.0, 65536.0);
  if (!window.empty()) {
    sc.window = {static_cast<int>(window[0]), static_cast<int>(window[1]), static_cast<int>(window[2]),
                 static_cast<int>(window[3])};
    if (sc.window.width_px < 1 || sc.window.height_px < 1 ||
        sc.window.x0_px + sc.window.width_px > sc.camera.width_px ||
        sc.window.y0_px + sc.window.height_px > sc.camera.height_px) {
      throw InputError(source_name, "window_px", "window must lie on the detector",
                       "[" + std::to_string(sc.window.x0_px) + ", " + std::to_string(sc.window.y0_px) + ", " +
                           std::to_string(sc.window.width_px) + ", " + std::to_string(sc.window.height_px) + "]",
                       "x0 + width <= camera.width_px, y0 + height <= camera.height_px, width, height >= 1");
    }
  }
  top.RejectUnknown({"kind", "seed", "frames", "threads", "exposure_s", "sky_background_vmag_per_arcsec2",
                     "catalog", "attitude", "camera", "psf", "detector", "output", "window_px"});
  YAML::Emitter emitter;
  emitter << root;
  sc.canonical_text = emitter.c_str();
  return sc;
}

SkyScenario LoadSkyScenario(const std::string& path) {
  return ParseSkyScenario(ReadFileToString(path), path);
}

SkyScenario DefaultSkyScenario() {
  return ParseSkyScenario(kDefaultSkyScenarioYaml, "<embedded default scenario>");
}

std::string ScenarioHash(const SkyScenario& scenario) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : scenario.canonical_text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

sim::Attitude ScenarioAttitude(const SkyScenario& sc) {
  if (sc.quaternion_wxyz) {
    const auto& q = *sc.quaternion_wxyz;
    return sim::Attitude::FromQuaternionWxyz(q[0], q[1], q[2], q[3]);
  }
  return sim::Attitude::FromRaDecRoll(sc.ra_rad, sc.dec_rad, sc.roll_rad);
}

}  // namespace starsim::scenarios
