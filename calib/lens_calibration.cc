#include "calib/lens_calibration.h"

#include <fftw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include "core/errors.h"
#include "core/parallel.h"

namespace starsim::calib {
namespace {

// Fit units: the Ceres parameters are θ / scale (conditioning).
constexpr std::array<double, kLensParamCount> kScale = {1e-4, 1e-4, 1e-8, 1e-8, 1e-8, 1e-8, 1e-8,
                                                       1e-4, 1e-4, 1e-4, 1e-6, 1e-6, 1e-6};

Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// ---- Fourier-optics stamp (the sampling of optics/seidel.cc MonochromaticPsf) ----

std::mutex& PlannerMutex() {
  static std::mutex m;
  return m;
}

using optics::PupilMask;

PupilMask MakeMask(const LensSurveyOptics& o, double h, double ct, double st, double wavelength_m, double dx_m) {
  optics::SeidelLens lens;
  lens.obscuration = o.obscuration;
  lens.vignetting = o.vignetting;
  return optics::MakePupilMask(lens, h, ct, st, wavelength_m, o.f_number, dx_m, o.grid_n);
}

// One thread's FFT buffer, plans and pupil masks (masks depend on the field
// only through vignetting).
struct Workspace {
  int n = 0;
  fftwf_complex* buf = nullptr;
  std::map<int, fftwf_plan> rows;
  std::map<std::tuple<double, double, double>, PupilMask> masks;
  explicit Workspace(int size) : n(size) {
    std::lock_guard<std::mutex> lock(PlannerMutex());
    buf = fftwf_alloc_complex(static_cast<size_t>(n) * n);
    std::memset(buf, 0, sizeof(fftwf_complex) * n * n);
  }
  ~Workspace() {
    std::lock_guard<std::mutex> lock(PlannerMutex());
    for (auto& kv : rows) fftwf_destroy_plan(kv.second);
    for (auto& kv : column_plans) fftwf_destroy_plan(kv.second);
    fftwf_free(buf);
  }
  // The 2-D FFT: rows of the pupil band, then only the columns [col_begin,
  // col_end) of the image that the stamp window needs.
  void Transform(int row_begin, int row_end, int col_begin, int col_end) {
    const int count = row_end - row_begin, cols = col_end - col_begin;
    auto it = rows.find(count);
    if (it == rows.end()) {
      std::lock_guard<std::mutex> lock(PlannerMutex());
      int dims[1] = {n};
      it = rows.emplace(count, fftwf_plan_many_dft(1, dims, count, buf, nullptr, 1, n, buf, nullptr, 1, n, FFTW_FORWARD,
                                                    FFTW_ESTIMATE | FFTW_UNALIGNED)).first;
    }
    fftwf_execute_dft(it->second, buf + static_cast<size_t>(row_begin) * n, buf + static_cast<size_t>(row_begin) * n);
    auto ct = column_plans.find(cols);
    if (ct == column_plans.end()) {
      std::lock_guard<std::mutex> lock(PlannerMutex());
      int dims[1] = {n};
      ct = column_plans.emplace(cols, fftwf_plan_many_dft(1, dims, cols, buf, nullptr, n, 1, buf, nullptr, n, 1, FFTW_FORWARD,
                                                          FFTW_ESTIMATE | FFTW_UNALIGNED)).first;
    }
    fftwf_execute_dft(ct->second, buf + col_begin, buf + col_begin);
  }
  std::map<int, fftwf_plan> column_plans;
};

Workspace& ThreadWorkspace(int n) {
  thread_local std::unique_ptr<Workspace> ws;
  if (!ws || ws->n != n) ws = std::make_unique<Workspace>(n);
  return *ws;
}

// Per sample column (row) of the fine grid: the pixel its left (top) part
// falls in and that part's fraction (the rest goes to the next pixel).
void SampleToPixel(double chief_px, int n, int s, int origin, std::vector<int>* pix, std::vector<double>* frac) {
  pix->resize(n), frac->resize(n);
  for (int i = 0; i < n; ++i) {
    const double left = chief_px + (i - n / 2 - 0.5) / s;
    const double p = std::floor(left);
    (*pix)[i] = static_cast<int>(p) - origin;
    (*frac)[i] = std::min(1.0, (p + 1.0 - left) * s);
  }
}

}  // namespace

const char* LensParamName(int i) {
  static const char* names[] = {"L_x", "L_y", "W040", "W131", "W222", "W220", "W311",
                                "Phi_I", "Theta_I", "Psi_I", "I_x", "I_y", "I_z"};
  return names[i];
}
const char* LensParamUnit(int i) {
  if (i <= kLy) return "mm";
  if (i <= kW311) return "um";
  if (i <= kPsiI) return "deg";
  return "um";
}
double LensParamReportScale(int i) {
  if (i <= kLy) return 1e3;
  if (i <= kW311) return 1e6;
  if (i <= kPsiI) return 180 / M_PI;
  return 1e6;
}

SpectralNodes EqualElectronNodes(const Spectrum& lamp, const QuantumEfficiency& qe, int per_channel) {
  STARSIM_CHECK(per_channel >= 1);
  SpectralNodes nodes;
  std::array<double, 3> total{};
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < WavelengthGrid::kCount; ++i) total[c] += lamp[i] * qe.channel[c][i];
  }
  STARSIM_CHECK(total[1] > 0);
  for (int c = 0; c < 3; ++c) {
    double acc = 0, sum_w = 0, sum_wl = 0;
    int bin = 0;
    for (int i = 0; i < WavelengthGrid::kCount && bin < per_channel; ++i) {
      const double e = lamp[i] * qe.channel[c][i];
      acc += e, sum_w += e, sum_wl += e * WavelengthGrid::WavelengthNm(i);
      if (acc >= total[c] * (bin + 1) / per_channel || i == WavelengthGrid::kCount - 1) {
        nodes.wavelength_m[c].push_back(sum_w > 0 ? 1e-9 * sum_wl / sum_w : 550e-9);
        nodes.weight[c].push_back(sum_w / total[1]);
        sum_w = sum_wl = 0;
        ++bin;
      }
    }
  }
  return nodes;
}

double LensSurveyOptics::CornerRadiusM() const { return 0.5 * std::hypot(width_px, height_px) * pitch_m; }

ChiefRay PredictChiefRay(const LensSurveyOptics& o, const LensParams& p, const PlatformAngles& a) {
  ChiefRay r;
  const Eigen::Vector3d beam =
      Eigen::Vector3d(p[kLx] / o.collimator_focal_length_m, p[kLy] / o.collimator_focal_length_m, 1.0).normalized();
  const Eigen::Vector3d d = Rz(a.roll_rad).transpose() * Ry(a.yaw_rad).transpose() * Rx(a.pitch_rad).transpose() * beam;
  if (d.z() <= 0) return r;
  const double f = o.focal_length_m;
  const Eigen::Vector2d ideal(f * d.x() / d.z(), f * d.y() / d.z());
  const double rad = ideal.norm();
  r.h = rad / o.CornerRadiusM();
  const double dr = 2.0 * o.f_number * p[kW311] * r.h * r.h * r.h;  // W311 tilt
  const Eigen::Vector2d distorted = rad > 0 ? Eigen::Vector2d(ideal * (1.0 + dr / rad)) : ideal;
  const Eigen::Vector3d q(distorted.x(), distorted.y(), f);
  const Eigen::Matrix3d c_si = Rz(p[kPsiI]) * Ry(p[kThetaI]) * Rx(p[kPhiI]);
  const Eigen::Vector3d n = c_si.col(2), p0(p[kIx], p[kIy], f + p[kIz]);
  const double s = n.dot(p0) / n.dot(q);
  const Eigen::Vector3d rel = s * q - p0;
  r.x_px = 0.5 * o.width_px + c_si.col(0).dot(rel) / o.pitch_m;
  r.y_px = 0.5 * o.height_px + c_si.col(1).dot(rel) / o.pitch_m;
  r.azimuth_rad = std::atan2(ideal.y(), ideal.x()) - p[kPsiI];
  const double source = std::isfinite(o.source_distance_m) ? f * f / (o.source_distance_m - f) : 0.0;
  r.w020_m = (source - (s - 1.0) * f) / (8.0 * o.f_number * o.f_number);
  r.ok = std::isfinite(r.x_px) && std::isfinite(r.y_px);
  return r;
}

LocalWavefront LocalWavefrontOf(const LensParams& p, const ChiefRay& r) {
  return {r.w020_m + p[kW220] * r.h * r.h, p[kW040], p[kW131] * r.h, p[kW222] * r.h * r.h};
}

void RenderLensStamp(const LensSurveyOptics& o, const LocalWavefront& w, double h, double azimuth_rad, double x_px,
                     double y_px, const PixelWindow& window, WindowPixels* out) {
  const int n = o.grid_n, s = o.samples_per_pixel;
  const double dx = o.pitch_m / s;
  Workspace& ws = ThreadWorkspace(n);
  out->window = window;
  const size_t npx = static_cast<size_t>(window.width) * window.height;
  out->signal_e.assign(npx, 0.0);
  out->channel.resize(npx);
  out->mono = o.bayer == detector::BayerPattern::kMono;
  for (int j = 0; j < window.height; ++j) {
    for (int i = 0; i < window.width; ++i) {
      out->channel[static_cast<size_t>(j) * window.width + i] =
          out->mono ? 1 : static_cast<int>(detector::ChannelAt(o.bayer, window.x0 + i, window.y0 + j));
    }
  }
  std::vector<int> pix_x, pix_y;
  std::vector<double> frac_x, frac_y;
  SampleToPixel(x_px, n, s, window.x0, &pix_x, &frac_x);
  SampleToPixel(y_px, n, s, window.y0, &pix_y, &frac_y);
  // Only the samples that reach the window: a pixel column p in it takes samples i with pix_x[i] ∈ {p − 1, p}.
  auto span = [n](const std::vector<int>& pix, int size, int* begin, int* end) {
    *begin = n, *end = 0;
    for (int i = 0; i < n; ++i) {
      if (pix[i] + 1 >= 0 && pix[i] < size) *begin = std::min(*begin, i), *end = std::max(*end, i + 1);
    }
    if (*begin >= *end) *begin = 0, *end = 1;
  };
  int col_begin, col_end, row_begin, row_end;
  span(pix_x, window.width, &col_begin, &col_end);
  span(pix_y, window.height, &row_begin, &row_end);
  const double ct = std::cos(azimuth_rad), st = std::sin(azimuth_rad);
  const float ctf = static_cast<float>(ct), stf = static_cast<float>(st);
  for (int c = 0; c < 3; ++c) {
    if (out->mono && c != 1) continue;
    for (size_t k = 0; k < o.nodes.wavelength_m[c].size(); ++k) {
      const double lambda = o.nodes.wavelength_m[c][k];
      const auto key = std::make_tuple(lambda, o.vignetting > 0 ? h : 0.0, o.vignetting > 0 ? azimuth_rad : 0.0);
      auto it = ws.masks.find(key);
      if (it == ws.masks.end()) {
        if (ws.masks.size() > 64) ws.masks.clear();
        it = ws.masks.emplace(key, MakeMask(o, h, ct, st, lambda, dx)).first;
      }
      const PupilMask& m = it->second;
      std::memset(ws.buf, 0, sizeof(fftwf_complex) * n * n);
      const double kw = 2.0 * M_PI / lambda;
      const float af = static_cast<float>(kw * w.a_m), bf = static_cast<float>(kw * w.b_m),
                  cf = static_cast<float>(kw * w.c_m), df = static_cast<float>(kw * w.d_m);
      for (size_t q = 0; q < m.index.size(); ++q) {
        const float px = m.px[q], py = m.py[q];
        const float rho2 = px * px + py * py, pr = px * ctf + py * stf;
        const float phase = rho2 * (af + bf * rho2 + cf * pr) + pr * (df * pr);
        ws.buf[m.index[q]][0] = m.amplitude[q] * std::cos(phase);
        ws.buf[m.index[q]][1] = m.amplitude[q] * std::sin(phase);
      }
      ws.Transform(m.row_begin, m.row_end, col_begin, col_end);
      const double weight = o.nodes.weight[c][k] / m.norm;
      for (int jy = row_begin; jy < row_end; ++jy) {
        for (int ix = col_begin; ix < col_end; ++ix) {
          const fftwf_complex& z = ws.buf[static_cast<size_t>(jy) * n + ix];
          const double v = weight * (static_cast<double>(z[0]) * z[0] + static_cast<double>(z[1]) * z[1]);
          for (int by = 0; by < 2; ++by) {
            const int yy = pix_y[jy] + by;
            const double fy = by ? 1.0 - frac_y[jy] : frac_y[jy];
            if (fy <= 0 || yy < 0 || yy >= window.height) continue;
            for (int bx = 0; bx < 2; ++bx) {
              const int xx = pix_x[ix] + bx;
              const double fx = bx ? 1.0 - frac_x[ix] : frac_x[ix];
              if (fx <= 0 || xx < 0 || xx >= window.width) continue;
              const size_t k2 = static_cast<size_t>(yy) * window.width + xx;
              if (out->channel[k2] == c || out->mono) out->signal_e[k2] += v * fx * fy;
            }
          }
        }
      }
    }
  }
}

namespace {

constexpr double kStampScale = 1e4;  // noiseless stamps in "electrons" of this many green electrons

BvnFit FitStamp(const LensSurveyOptics& o, const LocalWavefront& w, const ChiefRay& r, const PixelWindow& window,
                const BvnFit* start) {
  WindowPixels px;
  RenderLensStamp(o, w, r.h, r.azimuth_rad, r.x_px, r.y_px, window, &px);
  for (double& v : px.signal_e) v *= kStampScale;
  BvnFitOptions fo;
  fo.tight = true;
  fo.covariance = false;
  return FitBvn(px, fo, start);
}

// The predicted statistic of one image: the centroid from the stamp at the
// predicted chief ray (its BVN offset δ from the chief ray added to the
// chief ray), the shape from the stamp rendered where the measured spot is
// (μ_meas − δ): the pixel phase changes the fitted shape, and the joint noise
// moves the spot by ~0.2 px.
struct Prediction {
  bool ok = false;
  ChiefRay chief;
  LocalWavefront lw;
  double render_x_px = 0, render_y_px = 0;  // chief ray of the shape stamp
  BvnFit shape_fit;
  Eigen::Matrix<double, 5, 1> value;
};

Prediction PredictImage(const LensSurveyOptics& o, const LensParams& p, const PlatformAngles& a, const PixelWindow& window,
                        const BvnFit& measured) {
  Prediction out;
  out.chief = PredictChiefRay(o, p, a);
  if (!out.chief.ok) return out;
  out.lw = LocalWavefrontOf(p, out.chief);
  const BvnFit at_chief = FitStamp(o, out.lw, out.chief, window, &measured);
  if (!at_chief.ok) return out;
  const double dx = at_chief.x_px - out.chief.x_px, dy = at_chief.y_px - out.chief.y_px;
  ChiefRay moved = out.chief;
  moved.x_px = measured.x_px - dx, moved.y_px = measured.y_px - dy;
  out.render_x_px = moved.x_px, out.render_y_px = moved.y_px;
  out.shape_fit = FitStamp(o, out.lw, moved, window, &at_chief);
  if (!out.shape_fit.ok) return out;
  out.value << at_chief.x_px, at_chief.y_px, out.shape_fit.shape.sigma_x_px, out.shape_fit.shape.sigma_y_px,
      out.shape_fit.shape.rho;
  out.ok = true;
  return out;
}

LensParams FromX(const double* x) {
  LensParams p;
  for (int i = 0; i < kLensParamCount; ++i) p[i] = x[i] * kScale[i];
  return p;
}

// One survey image's measurement and its whitening.
struct Observation {
  PlatformAngles angles;
  PixelWindow window;
  BvnFit measured;
  Eigen::Matrix<double, 5, 5> whiten;  // L⁻¹, C = L Lᵀ
};

struct GeometryResidual {
  const LensSurveyOptics* o;
  const Observation* obs;
  bool operator()(const double* x, double* r) const {
    const ChiefRay c = PredictChiefRay(*o, FromX(x), obs->angles);
    if (!c.ok) return false;
    const Eigen::Vector2d d(obs->measured.x_px - c.x_px, obs->measured.y_px - c.y_px);
    const Eigen::Vector2d w = obs->whiten.topLeftCorner<2, 2>() * d;
    r[0] = w(0), r[1] = w(1);
    return true;
  }
};

class ImageCost final : public ceres::SizedCostFunction<5, kLensParamCount> {
 public:
  ImageCost(const LensSurveyOptics* o, const Observation* obs) : o_(o), obs_(obs) {}
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const LensParams p = FromX(x[0]);
    const Prediction pr = PredictImage(*o_, p, obs_->angles, obs_->window, obs_->measured);
    if (!pr.ok) return false;
    const Eigen::Matrix<double, 5, 1> pred = pr.value;
    Eigen::Map<Eigen::Matrix<double, 5, 1>> res_map(residuals);
    res_map = obs_->whiten * (obs_->measured.Vector() - pred);
    if (!jacobians || !jacobians[0]) return true;
    // ∂pred/∂(a, b, c, d): finite differences of the shape stamp's fit (its
    // centre moves with the coma offset δ like the chief-ray stamp's).
    constexpr double kStepM = 2e-9;
    ChiefRay moved = pr.chief;
    moved.x_px = pr.render_x_px, moved.y_px = pr.render_y_px;
    const Eigen::Matrix<double, 5, 1> base = pr.shape_fit.Vector();
    Eigen::Matrix<double, 5, 4> d_lw;
    for (int m = 0; m < 4; ++m) {
      LocalWavefront w2 = pr.lw;
      (m == 0 ? w2.a_m : m == 1 ? w2.b_m : m == 2 ? w2.c_m : w2.d_m) += kStepM;
      const BvnFit f = FitStamp(*o_, w2, moved, obs_->window, &pr.shape_fit);
      if (!f.ok) return false;
      d_lw.col(m) = (f.Vector() - base) / kStepM;
    }
    const LensParams& p_ref = p;
    // ∂(x, y, a, b, c, d)/∂θ through the chief ray (cheap, central differences).
    Eigen::Map<Eigen::Matrix<double, 5, kLensParamCount, Eigen::RowMajor>> jac(jacobians[0]);
    for (int j = 0; j < kLensParamCount; ++j) {
      const double step = 1e-3 * kScale[j];
      LensParams pp = p_ref, pm = p_ref;
      pp[j] += step, pm[j] -= step;
      const ChiefRay cp = PredictChiefRay(*o_, pp, obs_->angles), cm = PredictChiefRay(*o_, pm, obs_->angles);
      const LocalWavefront wp = LocalWavefrontOf(pp, cp), wm = LocalWavefrontOf(pm, cm);
      Eigen::Matrix<double, 5, 1> dpred = Eigen::Matrix<double, 5, 1>::Zero();
      dpred(0) = (cp.x_px - cm.x_px) / (2 * step);
      dpred(1) = (cp.y_px - cm.y_px) / (2 * step);
      const Eigen::Vector4d dw((wp.a_m - wm.a_m) / (2 * step), (wp.b_m - wm.b_m) / (2 * step),
                               (wp.c_m - wm.c_m) / (2 * step), (wp.d_m - wm.d_m) / (2 * step));
      dpred += d_lw * dw;
      jac.col(j) = -obs_->whiten * dpred * kScale[j];
    }
    return true;
  }

 private:
  const LensSurveyOptics* o_;
  const Observation* obs_;
};

Eigen::Matrix<double, 5, 5> Whitening(const LensSurveyOptics& o, const LensParams& p, const Observation& obs) {
  Eigen::Matrix<double, 5, 5> cov = obs.measured.cov;
  // The platform's joint noise moves the spot: J diag(σ²) Jᵀ.
  Eigen::Matrix<double, 2, 3> j;
  const double step = 1e-6;
  for (int k = 0; k < 3; ++k) {
    PlatformAngles ap = obs.angles, am = obs.angles;
    double* vp = k == 0 ? &ap.roll_rad : k == 1 ? &ap.pitch_rad : &ap.yaw_rad;
    double* vm = k == 0 ? &am.roll_rad : k == 1 ? &am.pitch_rad : &am.yaw_rad;
    *vp += step, *vm -= step;
    const ChiefRay cp = PredictChiefRay(o, p, ap), cm = PredictChiefRay(o, p, am);
    j(0, k) = (cp.x_px - cm.x_px) / (2 * step);
    j(1, k) = (cp.y_px - cm.y_px) / (2 * step);
  }
  cov.topLeftCorner<2, 2>() += o.platform_noise_rad * o.platform_noise_rad * j * j.transpose();
  const Eigen::Matrix<double, 5, 5> l = cov.llt().matrixL();
  return l.triangularView<Eigen::Lower>().solve(Eigen::Matrix<double, 5, 5>::Identity());
}

// Stops the model fit once it cannot move by a meaningful amount: a
// successful step that lowers χ² (= 2 cost) by < 1, or two rejected steps in
// a row (the noiseless stamp fits leave ~1e-3 of noise on the cost).
class StopWhenConverged final : public ceres::IterationCallback {
 public:
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (it.iteration == 0) return ceres::SOLVER_CONTINUE;
    rejected_ = it.step_is_successful ? 0 : rejected_ + 1;
    if ((it.step_is_successful && 2.0 * it.cost_change < 1.0) || rejected_ >= 2) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    return ceres::SOLVER_CONTINUE;
  }

 private:
  int rejected_ = 0;
};

void FixParams(ceres::Problem* problem, double* x, const std::vector<int>& fixed) {
  if (fixed.empty()) return;
  if (static_cast<int>(fixed.size()) == kLensParamCount) {
    problem->SetParameterBlockConstant(x);
  } else {
    problem->SetManifold(x, new ceres::SubsetManifold(kLensParamCount, fixed));
  }
}

std::string Signed(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%+.2f", v);
  return b;
}


// Throws InputError when n images cannot constrain free_count parameters.
void CheckImageCount(size_t n, int free_count) {
  if (static_cast<int>(n) * 2 < free_count + 1) {
    throw InputError("lens calibration", "images", "too few usable survey images", std::to_string(n),
                     std::string(">= ") + std::to_string(free_count / 2 + 1) + " ok images with angle records");
  }
}

// Stage 1: the geometric parameters x from the chief ray (robust loss: a
// wrong angle record is an outlier).
void FitGeometry(const LensSurveyOptics& o, const std::vector<Observation>& obs, const LensCalibrationOptions& options,
                 int threads, double* x) {
  ceres::Problem problem;
  for (const auto& ob : obs) {
    auto* cost = new ceres::NumericDiffCostFunction<GeometryResidual, ceres::CENTRAL, 2, kLensParamCount>(
        new GeometryResidual{&o, &ob});
    problem.AddResidualBlock(cost, new ceres::CauchyLoss(5.0), x);
  }
  std::vector<int> fixed;
  for (int i = 0; i < kLensParamCount; ++i) {
    const bool geometric = i == kLx || i == kLy || i == kW311 || i == kPsiI || i == kIx || i == kIy;
    if (!geometric || options.fixed[i]) fixed.push_back(i);
  }
  FixParams(&problem, x, fixed);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 100;
  so.num_threads = threads;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
}

// Mismatched angle records: drops (and flags in records) the observations
// whose centroids lie far from where their angles put them under x, then
// re-whitens the rest at x.
void DropMismatched(const LensSurveyOptics& o, const LensCalibrationOptions& options, const double* x,
                    int free_count, std::vector<SurveyRecord>* records, std::vector<Observation>* obs,
                    std::vector<int>* index, LensCalibrationResult* res) {
  const LensParams p = FromX(x);
  std::vector<Observation> kept;
  std::vector<int> kept_index;
  for (size_t k = 0; k < obs->size(); ++k) {
    const ChiefRay c = PredictChiefRay(o, p, (*obs)[k].angles);
    const double miss = std::hypot((*obs)[k].measured.x_px - c.x_px, (*obs)[k].measured.y_px - c.y_px);
    if (!c.ok || miss > options.mismatch_px) {
      SurveyRecord& r = (*records)[(*index)[k]];
      r.status = SurveyStatus::kMismatchedAngles;
      r.reason = "spot " + FormatValue(miss) + " px from where its angle record puts it (> " +
                 FormatValue(options.mismatch_px) + " px)";
      ++res->mismatched;
      continue;
    }
    kept.push_back((*obs)[k]);
    kept_index.push_back((*index)[k]);
  }
  obs->swap(kept);
  index->swap(kept_index);
  CheckImageCount(obs->size(), free_count);
  for (auto& ob : *obs) ob.whiten = Whitening(o, p, ob);
}

// Stage 2 proper: the shape fit of every free parameter, logged to stderr.
void SolveShape(ceres::Problem* problem, const LensCalibrationOptions& options, int threads,
                LensCalibrationResult* res) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.num_threads = threads;
  so.function_tolerance = 1e-6;  // and StopWhenConverged: Δχ² < 1 is well inside 1σ of every parameter
  so.parameter_tolerance = 1e-8;
  so.logging_type = ceres::SILENT;
  StopWhenConverged stop;
  so.callbacks.push_back(&stop);
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem, &summary);
  res->iterations = static_cast<int>(summary.iterations.size());
  for (const auto& it : summary.iterations) {
    std::fprintf(stderr, "progress: lens model iteration %d: cost %.6g%s\n", it.iteration, it.cost, it.step_is_successful ? "" : " (step rejected)");
  }
  std::fprintf(stderr, "progress: lens model stage 2: %d iterations, cost %.6g -> %.6g (%s)\n", res->iterations,
               summary.initial_cost, summary.final_cost, ceres::TerminationTypeToString(summary.termination_type));
}

// The three right singular vectors (columns of v) of the smallest singular
// values sv, each as its three largest components over free_index.
std::vector<std::string> WeakDirections(const Eigen::VectorXd& sv, const Eigen::MatrixXd& v,
                                        const std::vector<int>& free_index) {
  std::vector<std::string> out;
  for (int k = static_cast<int>(sv.size()) - 1; k >= 0 && k >= static_cast<int>(sv.size()) - 3; --k) {
    std::vector<std::pair<double, int>> parts;
    for (int a = 0; a < static_cast<int>(free_index.size()); ++a) parts.push_back({v(a, k), free_index[a]});
    std::sort(parts.begin(), parts.end(), [](auto& l, auto& r) { return std::fabs(l.first) > std::fabs(r.first); });
    char head[96];
    std::snprintf(head, sizeof head, "singular value %.3g (of max %.3g):", sv(k), sv(0));
    std::string d = head;
    for (size_t q = 0; q < std::min<size_t>(3, parts.size()); ++q) {
      d.push_back(' ');
      d.append(Signed(parts[q].first));
      d.push_back(' ');
      d.append(LensParamName(parts[q].second));
    }
    out.push_back(d);
  }
  return out;
}

// χ², covariance and identifiability from the Jacobian at the optimum.
void FillCovariance(ceres::Problem* problem, const std::vector<int>& free_index, int threads,
                    LensCalibrationResult* res_out) {
  LensCalibrationResult& res = *res_out;
  double cost = 0;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  ceres::Problem::EvaluateOptions eo;
  eo.num_threads = threads;
  problem->Evaluate(eo, &cost, &residuals, nullptr, &crs);
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) jac(r, crs.cols[k]) = crs.values[k];
  }
  STARSIM_CHECK(jac.cols() == static_cast<int>(free_index.size()));
  res.chi2 = 2 * cost;
  res.dof = static_cast<int>(residuals.size()) - static_cast<int>(free_index.size());
  const Eigen::VectorXd norms = jac.colwise().norm();
  Eigen::MatrixXd jn = jac;
  for (int c = 0; c < jn.cols(); ++c) jn.col(c) /= norms(c) > 0 ? norms(c) : 1.0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(jn, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  for (int k = 0; k < sv.size(); ++k) res.singular_values.push_back(sv(k));
  // (JᵀJ)⁻¹ by the SVD, in normalised columns, then back to fit units.
  Eigen::VectorXd inv_s2(sv.size());
  for (int k = 0; k < sv.size(); ++k) inv_s2(k) = sv(k) > 1e-12 * sv(0) ? 1.0 / (sv(k) * sv(k)) : 0.0;
  const Eigen::MatrixXd cov_n = svd.matrixV() * inv_s2.asDiagonal() * svd.matrixV().transpose();
  const double inflate = res.dof > 0 ? std::max(1.0, std::sqrt(res.chi2 / res.dof)) : 1.0;
  res.correlation = Eigen::MatrixXd::Identity(kLensParamCount, kLensParamCount);
  for (int a = 0; a < static_cast<int>(free_index.size()); ++a) {
    const int i = free_index[a];
    const double var_x = cov_n(a, a) / (norms(a) * norms(a));
    res.sigma[i] = inflate * std::sqrt(var_x) * kScale[i];
    // Variance inflation: marginal over conditional variance (1 = independent).
    const double vif = cov_n(a, a);
    res.identifiable[i] = vif < 100.0;
    for (int b = 0; b < static_cast<int>(free_index.size()); ++b) {
      res.correlation(i, free_index[b]) = cov_n(a, b) / std::sqrt(cov_n(a, a) * cov_n(b, b));
    }
    if (!res.identifiable[i]) {
      char note[96];
      std::snprintf(note, sizeof note, "%s: variance inflation %.0f; ", LensParamName(i), vif);
      res.identifiability_note += note;
    }
  }
  res.weak_directions = WeakDirections(sv, svd.matrixV(), free_index);
}

// Residuals and predictions per image (one more noiseless fit each).
void FillResiduals(const LensSurveyOptics& o, const std::vector<Observation>& obs, int threads,
                   LensCalibrationResult* res_out) {
  LensCalibrationResult& res = *res_out;
  res.residual.resize(obs.size());
  res.predicted.resize(obs.size());
  ParallelFor(static_cast<int64_t>(obs.size()), threads, [&](int64_t begin, int64_t end) {
    for (int64_t k = begin; k < end; ++k) {
      const Prediction pr = PredictImage(o, res.value, obs[k].angles, obs[k].window, obs[k].measured);
      const Eigen::Matrix<double, 5, 1> d = obs[k].measured.Vector() - pr.value;
      for (int q = 0; q < 5; ++q) res.residual[k][q] = d(q), res.predicted[k][q] = pr.value(q);
    }
  });
}

}  // namespace

LensCalibrationResult FitLensModel(const LensSurveyOptics& o, std::vector<SurveyRecord>* records,
                                   const LensCalibrationOptions& options) {
  LensCalibrationResult res;
  std::vector<Observation> obs;
  std::vector<int> index;
  for (size_t i = 0; i < records->size(); ++i) {
    const SurveyRecord& r = (*records)[i];
    if (r.status != SurveyStatus::kOk || !r.angles) continue;
    obs.push_back({*r.angles, r.window, r.fit, Eigen::Matrix<double, 5, 5>::Identity()});
    index.push_back(static_cast<int>(i));
  }
  const int free_count = static_cast<int>(std::count(options.fixed.begin(), options.fixed.end(), false));
  CheckImageCount(obs.size(), free_count);
  double x[kLensParamCount];
  for (int i = 0; i < kLensParamCount; ++i) x[i] = options.initial[i] / kScale[i];
  const int threads = ResolveThreadCount(options.threads);
  for (auto& ob : obs) ob.whiten = Whitening(o, options.initial, ob);

  // Stage 1: geometry from the chief ray, then the mismatched angle records out.
  const auto t0 = std::chrono::steady_clock::now();
  FitGeometry(o, obs, options, threads, x);
  DropMismatched(o, options, x, free_count, records, &obs, &index, &res);
  const auto t1 = std::chrono::steady_clock::now();
  res.stage1_s = std::chrono::duration<double>(t1 - t0).count();

  // Stage 2: all 13 against (μx, μy, σx, σy, ρ).
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (const auto& ob : obs) problem.AddResidualBlock(new ImageCost(&o, &ob), nullptr, x);
  std::vector<int> fixed, free_index;
  for (int i = 0; i < kLensParamCount; ++i) {
    if (options.fixed[i]) fixed.push_back(i); else free_index.push_back(i);
  }
  FixParams(&problem, x, fixed);
  if (options.shape_stage) SolveShape(&problem, options, threads, &res);
  // Covariance and identifiability from the Jacobian at the optimum.
  FillCovariance(&problem, free_index, threads, &res);
  res.value = FromX(x);
  res.images_used = static_cast<int>(obs.size());
  res.used_index = index;
  FillResiduals(o, obs, threads, &res);
  res.stage2_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  return res;
}

Eigen::Matrix<double, 5, 1> PredictMeasurement(const LensSurveyOptics& o, const LensParams& p, const PlatformAngles& a,
                                               const PixelWindow& window, const BvnFit& measured, bool* ok) {
  const Prediction pr = PredictImage(o, p, a, window, measured);
  if (ok) *ok = pr.ok;
  return pr.ok ? pr.value : Eigen::Matrix<double, 5, 1>::Constant(std::numeric_limits<double>::quiet_NaN());
}

BvnFit PredictBvn(const LensSurveyOptics& o, const LensParams& p, const PlatformAngles& a, const PixelWindow& window,
                  const BvnFit* start) {
  const ChiefRay c = PredictChiefRay(o, p, a);
  if (!c.ok) return {};
  return FitStamp(o, LocalWavefrontOf(p, c), c, window, start);
}

}  // namespace starsim::calib
