#include "optics/seidel.h"

#include <fftw3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <memory>
#include <mutex>

#include "core/errors.h"
#include "core/parallel.h"

namespace starsim::optics {
namespace {

// Largest FFT the table build accepts; beyond it the aberrations are rejected.
constexpr int kMaxGridN = 2048;
constexpr size_t kMaxColours = 8;
// Floats after each table: the stamp loop reads whole blocks of 16 past a row's end.
constexpr size_t kTablePad = 16;

// FFTW's planner is not thread safe; execution with new arrays is.
std::mutex& PlannerMutex() {
  static std::mutex m;
  return m;
}

// One thread's FFT buffers and plans for an n × n grid (single precision:
// the PSF is accumulated and normalised in double).
struct FftWorkspace {
  int n;
  fftwf_complex* pupil;   // also the image-plane amplitude after Transform()
  fftwf_plan columns;     // all n columns, in place
  std::vector<fftwf_plan> rows;  // rows[k]: k consecutive rows, in place (the pupil's band)
  int dirty_begin = 0, dirty_end = 0;  // rows that may hold non-zero pupil samples
  float* real;
  fftwf_complex* spectrum;
  fftwf_plan r2c, c2r;

  explicit FftWorkspace(int size) : n(size) {
    std::lock_guard<std::mutex> lock(PlannerMutex());
    pupil = fftwf_alloc_complex(static_cast<size_t>(n) * n);
    std::fill(reinterpret_cast<float*>(pupil), reinterpret_cast<float*>(pupil) + 2 * static_cast<size_t>(n) * n, 0.0f);
    real = fftwf_alloc_real(static_cast<size_t>(n) * n);
    spectrum = fftwf_alloc_complex(static_cast<size_t>(n) * (n / 2 + 1));
    int dims[1] = {n};
    columns = fftwf_plan_many_dft(1, dims, n, pupil, nullptr, n, 1, pupil, nullptr, n, 1, FFTW_FORWARD, FFTW_ESTIMATE);
    rows.assign(n + 1, nullptr);
    r2c = fftwf_plan_dft_r2c_2d(n, n, real, spectrum, FFTW_ESTIMATE);
    c2r = fftwf_plan_dft_c2r_2d(n, n, spectrum, real, FFTW_ESTIMATE);
  }
  ~FftWorkspace() {
    std::lock_guard<std::mutex> lock(PlannerMutex());
    fftwf_destroy_plan(columns);
    for (fftwf_plan p : rows) if (p) fftwf_destroy_plan(p);
    fftwf_destroy_plan(r2c);
    fftwf_destroy_plan(c2r);
    fftwf_free(pupil);
    fftwf_free(real);
    fftwf_free(spectrum);
  }
  // The 2-D forward FFT of the pupil, in place: the row transforms skip the
  // rows outside the pupil (zeros), then every column.
  void Transform(int row_begin, int row_end) {
    const int count = row_end - row_begin;
    if (!rows[count]) {
      std::lock_guard<std::mutex> lock(PlannerMutex());
      int dims[1] = {n};
      rows[count] = fftwf_plan_many_dft(1, dims, count, pupil, nullptr, 1, n, pupil, nullptr, 1, n, FFTW_FORWARD,
                                        FFTW_ESTIMATE | FFTW_UNALIGNED);
    }
    fftwf_execute_dft(rows[count], pupil + static_cast<size_t>(row_begin) * n, pupil + static_cast<size_t>(row_begin) * n);
    fftwf_execute_dft(columns, pupil, pupil);
    dirty_begin = 0, dirty_end = n;  // the transform filled every row
  }
  // Zeroes the rows a previous pupil or transform wrote.
  void Clear() {
    std::fill(reinterpret_cast<float*>(pupil + static_cast<size_t>(dirty_begin) * n),
              reinterpret_cast<float*>(pupil + static_cast<size_t>(dirty_end) * n), 0.0f);
    dirty_begin = dirty_end = 0;
  }
  FftWorkspace(const FftWorkspace&) = delete;
  FftWorkspace& operator=(const FftWorkspace&) = delete;
};

}  // namespace

PupilSample PupilCoverage(double obscuration, double px, double py, double hw, double vx, double vy) {
  auto inside = [&](double x, double y, bool* in_disc) {
    const double r2 = x * x + y * y;
    *in_disc = r2 <= 1.0;
    if (!*in_disc) return false;
    if (r2 < obscuration * obscuration) return false;
    const double ux = x + vx, uy = y + vy;  // the vignetting aperture, centred at −v
    return ux * ux + uy * uy <= 1.0;
  };
  const double r = std::hypot(px, py);
  const double edge = 1.5 * hw;
  const double rv = std::hypot(px + vx, py + vy);
  const bool near_edge = std::fabs(r - 1.0) < edge || (obscuration > 0 && std::fabs(r - obscuration) < edge) ||
                         ((vx != 0 || vy != 0) && std::fabs(rv - 1.0) < edge);
  if (!near_edge) {
    bool disc;
    const bool clear = inside(px, py, &disc);
    return {clear ? 1.0 : 0.0, disc ? 1.0 : 0.0};
  }
  int n_clear = 0, n_disc = 0;
  for (int b = 0; b < 4; ++b) {
    for (int a = 0; a < 4; ++a) {
      bool disc;
      n_clear += inside(px + hw * (a - 1.5) / 2.0, py + hw * (b - 1.5) / 2.0, &disc) ? 1 : 0;
      n_disc += disc ? 1 : 0;
    }
  }
  return {n_clear / 16.0, n_disc / 16.0};
}

PupilMask MakePupilMask(const SeidelLens& lens, double h, double cos_t, double sin_t, double wavelength_m,
                        double f_number, double dx_m, int n) {
  // Pupil radius in samples: the image-plane sample dx = λ F# (n / diameter).
  const double radius = 0.5 * n * dx_m / (wavelength_m * f_number);
  STARSIM_CHECK(radius < 0.5 * n - 2);
  const double vx = lens.vignetting * h * cos_t, vy = lens.vignetting * h * sin_t;
  const int centre = n / 2;
  const int reach = static_cast<int>(std::ceil(radius)) + 1;
  const double hw = 0.5 / radius;
  PupilMask m;
  for (int j = centre - reach; j <= centre + reach; ++j) {
    const double py = (j - centre) / radius;
    for (int i = centre - reach; i <= centre + reach; ++i) {
      const double px = (i - centre) / radius;
      const PupilSample cov = PupilCoverage(lens.obscuration, px, py, hw, vx, vy);
      if (cov.clear == 0.0) continue;
      m.index.push_back(j * n + i);
      // (−1)^(i+j) moves the chief ray from sample 0 to the grid centre (n/2, n/2).
      m.amplitude.push_back(static_cast<float>(((i + j) % 2 ? -1.0 : 1.0) * cov.clear));
      m.px.push_back(static_cast<float>(px));
      m.py.push_back(static_cast<float>(py));
    }
  }
  // The continuous disc's area (π radius² samples), not Parseval's Σ|P|²: the
  // grey rim samples hold less |P|² than area, the deficit being the halo
  // their sub-sample averaging tapers away (EdgeTaperCorrection); normalising
  // by Σ|P|² would lift the core by it instead (+0.4% at the default lens).
  m.norm = M_PI * radius * radius * n * n;
  m.row_begin = m.index.empty() ? 0 : m.index.front() / n;
  m.row_end = m.index.empty() ? 1 : m.index.back() / n + 1;
  return m;
}

namespace {

// Fills ws.pupil with P exp(i 2π W / λ) for a field point at height h whose
// radial direction on the detector is (cos_t, sin_t).
void FillPupil(const PupilMask& mask, const SeidelCoefficients& w, double h, double cos_t, double sin_t,
               double wavelength_m, bool include_tilt, FftWorkspace& ws) {
  ws.Clear();
  ws.dirty_begin = mask.row_begin, ws.dirty_end = mask.row_end;
  const double k = 2.0 * M_PI / wavelength_m;
  // W in waves·2π per term: ρ² (defocus + field curvature), ρ⁴, ρ² ρ_r (coma),
  // ρ_r² (astigmatism), ρ_r (distortion), with ρ_r = ρ cos φ the radial coordinate.
  const double a = k * (w.w020_m + w.w220_m * h * h), b = k * w.w040_m, c = k * w.w131_m * h,
               d = k * w.w222_m * h * h, t = include_tilt ? k * w.w311_m * h * h * h : 0.0;
  // Single precision: phases stay below ~10³ rad, so their error is < 1e-4 rad.
  const float af = static_cast<float>(a), bf = static_cast<float>(b), cf = static_cast<float>(c),
              df = static_cast<float>(d), tf = static_cast<float>(t);
  const float ctf = static_cast<float>(cos_t), stf = static_cast<float>(sin_t);
  const size_t count = mask.index.size();
  for (size_t q = 0; q < count; ++q) {
    const float px = mask.px[q], py = mask.py[q];
    const float rho2 = px * px + py * py, pr = px * ctf + py * stf;
    const float phase = rho2 * (af + bf * rho2 + cf * pr) + pr * (df * pr + tf);
    fftwf_complex& z = ws.pupil[mask.index[q]];
    z[0] = mask.amplitude[q] * std::cos(phase);
    z[1] = mask.amplitude[q] * std::sin(phase);
  }
}

// Adds weight[b] |amplitude|² into out[b] for each b (the chief ray is already at n/2).
template <typename T, size_t N>
void AccumulateIntensity(const FftWorkspace& ws, const std::array<double, N>& weight, int count,
                         const std::array<T*, N>& out) {
  const size_t total = static_cast<size_t>(ws.n) * ws.n;
  for (int b = 0; b < count; ++b) {
    const T w = static_cast<T>(weight[b]);
    T* dst = out[b];
    for (size_t q = 0; q < total; ++q) dst[q] += w * (ws.pupil[q][0] * ws.pupil[q][0] + ws.pupil[q][1] * ws.pupil[q][1]);
  }
}

// The PSF convolved with the pixel box (the ePSF), in place: exact for the
// sampled, band-limited PSF, by multiplying its spectrum by the box's
// transfer function sinc(π f_x p) sinc(π f_y p), with p = s samples.
// With `spline`, the result is instead the ePSF's cubic B-spline coefficients
// (the periodic prefilter 1 / (2/3 + cos(ω)/3) per axis, Unser 1999), which a
// 4 × 4 B-spline kernel then interpolates at any phase far more exactly than
// Catmull–Rom on the samples (1.5% vs 12% at 1.5 cycles/px for s = 6).
void ConvolvePixelBox(int samples_per_pixel, FftWorkspace& ws, float* image, bool spline) {
  const int n = ws.n;
  std::copy_n(image, static_cast<size_t>(n) * n, ws.real);
  fftwf_execute_dft_r2c(ws.r2c, ws.real, ws.spectrum);
  std::vector<double> tx(n / 2 + 1), ty(n);
  auto sinc = [&](int k) {
    const double x = M_PI * k * samples_per_pixel / n;
    return k == 0 ? 1.0 : std::sin(x) / x;
  };
  auto prefilter = [&](int k) { return spline ? 1.0 / (2.0 / 3.0 + std::cos(2 * M_PI * k / n) / 3.0) : 1.0; };
  for (int k = 0; k <= n / 2; ++k) tx[k] = sinc(k) * prefilter(k);
  for (int k = 0; k < n; ++k) ty[k] = sinc(k <= n / 2 ? k : k - n) * prefilter(k);
  // The pixel holds s² samples: the ePSF is their sum, the box average times s².
  const double scale = static_cast<double>(samples_per_pixel) * samples_per_pixel / (static_cast<double>(n) * n);
  for (int ky = 0; ky < n; ++ky) {
    for (int kx = 0; kx <= n / 2; ++kx) {
      fftwf_complex& z = ws.spectrum[static_cast<size_t>(ky) * (n / 2 + 1) + kx];
      const float f = static_cast<float>(tx[kx] * ty[ky] * scale);
      z[0] *= f;
      z[1] *= f;
    }
  }
  fftwf_execute_dft_c2r(ws.c2r, ws.spectrum, ws.real);
  std::copy_n(ws.real, static_cast<size_t>(n) * n, image);
}

// Largest |∇_ρ W| over the pupil (normalised coordinates, metres), tilt excluded.
double MaxWavefrontSlopeM(const SeidelCoefficients& w, double h) {
  const double a = w.w020_m + w.w220_m * h * h, b = w.w040_m, c = w.w131_m * h, d = w.w222_m * h * h;
  double best = 0.0;
  for (int ir = 1; ir <= 24; ++ir) {
    const double rho = ir / 24.0;
    for (int ia = 0; ia < 48; ++ia) {
      const double x = rho * std::cos(2 * M_PI * ia / 48), y = rho * std::sin(2 * M_PI * ia / 48);
      const double r2 = x * x + y * y;
      const double gx = 2 * a * x + 4 * b * r2 * x + c * (3 * x * x + y * y) + 2 * d * x;
      const double gy = 2 * a * y + 4 * b * r2 * y + 2 * c * x * y;
      best = std::max(best, std::hypot(gx, gy));
    }
  }
  return best;
}

std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The smallest FFT size s·g with g ≥ min_px even, only prime factors 2, 3, 5,
// 7, and at most 2⁴: FFTW's estimated plans for sizes with many factors of 2
// (384, 512) run 3–15× slower here (column strides hit the same cache sets).
int GoodGridSize(int s, int min_px) {
  for (int g = min_px + (min_px % 2);; g += 2) {
    int m = s * g, twos = 0;
    while (m % 2 == 0) m /= 2, ++twos;
    for (int p : {3, 5, 7}) while (m % p == 0) m /= p;
    if (m == 1 && twos <= 4) return s * g;
  }
}

void CheckRange(const std::string& source, const std::string& key, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    throw InputError(source, key, "out of range", FormatValue(v), "[" + FormatValue(lo) + ", " + FormatValue(hi) + "]");
  }
}

}  // namespace

SeidelLens SeidelLens::ThesisPrototype() {
  SeidelLens lens;
  lens.w.w020_m = 0.45e-6;   // on axis: a disc of diameter 8 F# W020 = 7.2 µm = 3.3 px
  lens.w.w040_m = 0.05e-6;
  lens.w.w131_m = 0.10e-6;   // centroid 2 F# W131 = 0.4 µm (0.18 px) outward at the corner
  lens.w.w222_m = 0.20e-6;   // corner: tangential 0.75 µm → 5.5 px, sagittal 0.55 µm → 4.0 px
  lens.w.w220_m = 0.10e-6;
  lens.w.w311_m = -4.5e-6;   // barrel: 2 F# W311 = −18 µm (−8.2 px, −0.5%) at the corner
  return lens;
}

double SeidelWavefrontM(const SeidelCoefficients& w, double h, double rho, double cos_phi, bool include_tilt) {
  const double r2 = rho * rho, rc = rho * cos_phi;
  double out = w.w020_m * r2 + w.w040_m * r2 * r2 + w.w131_m * h * r2 * rc + w.w222_m * h * h * rc * rc +
               w.w220_m * h * h * r2;
  if (include_tilt) out += w.w311_m * h * h * h * rc;
  return out;
}

double PsfGrid::Sum() const {
  double s = 0.0;
  for (double v : value) s += v;
  return s;
}

PsfGrid MonochromaticPsf(const SeidelLens& lens, double f_number, double h, double azimuth_rad,
                         double wavelength_m, int n, double dx_m, bool include_tilt) {
  FftWorkspace ws(n);
  const double ct = std::cos(azimuth_rad), st = std::sin(azimuth_rad);
  const PupilMask mask = MakePupilMask(lens, h, ct, st, wavelength_m, f_number, dx_m, n);
  FillPupil(mask, lens.w, h, ct, st, wavelength_m, include_tilt, ws);
  ws.Transform(mask.row_begin, mask.row_end);
  PsfGrid g;
  g.n = n;
  g.dx_m = dx_m;
  g.value.assign(static_cast<size_t>(n) * n, 0.0);
  AccumulateIntensity<double, 1>(ws, {1.0 / mask.norm}, 1, {g.value.data()});
  return g;
}

DistortionParams DistortionWithSeidelW311(const CameraParams& camera, double w311_m, const std::string& source) {
  DistortionParams d = camera.distortion;
  if (w311_m == 0.0) return d;
  if (d.model == DistortionModel::kThesisRadial) {
    throw InputError(source, "psf.w311_um", "cannot be combined with camera.distortion.model thesis_radial",
                     FormatValue(w311_m * 1e6), "0 with thesis_radial; any value with none or brown_conrady");
  }
  const Camera cam(camera);
  const Eigen::Vector2d c = cam.principal_point_px();
  double corner_px = 0.0;
  for (double x : {0.0, static_cast<double>(camera.width_px)}) {
    for (double y : {0.0, static_cast<double>(camera.height_px)}) corner_px = std::max(corner_px, std::hypot(x - c.x(), y - c.y()));
  }
  const double r_max = corner_px / cam.focal_length_px();
  const double k1 = 2.0 * cam.f_number() * w311_m / (camera.focal_length_m * r_max * r_max * r_max);
  if (d.model == DistortionModel::kNone) {
    d = DistortionParams{};
    d.model = DistortionModel::kBrownConrady;
  }
  d.k1 += k1;
  return d;
}

SeidelPsf::SeidelPsf(const SeidelLens& lens, const Camera& camera, const QuantumEfficiency& qe,
                     const SeidelPsfOptions& options)
    : lens_(lens), options_(options) {
  const auto start = std::chrono::steady_clock::now();
  Build(camera, qe);
  info_.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int SeidelPsf::NodeIndex(int h_index, int theta_index) const {
  return h_index == 0 ? 0 : 1 + (h_index - 1) * options_.azimuth_nodes + theta_index;
}

// The table build, in four phases: inputs and geometry, wavelength nodes,
// sampling (s, window, grid), the field nodes' ePSF tables.
void SeidelPsf::Build(const Camera& camera, const QuantumEfficiency& qe) {
  CheckInputs(camera);
  ChooseWavelengths(qe);
  const int n = ChooseSampling();
  BuildFieldNodes(n);
}

void SeidelPsf::CheckInputs(const Camera& camera) {
  const std::string& src = options_.source;
  f_number_ = camera.f_number();
  pitch_m_ = camera.params().pitch_m;
  CheckRange(src, "camera f-number", f_number_, 0.3, 1000.0);
  const SeidelCoefficients& w = lens_.w;
  for (auto [key, v] : {std::pair<const char*, double>{"psf.w020_um", w.w020_m}, {"psf.w040_um", w.w040_m},
                        {"psf.w131_um", w.w131_m}, {"psf.w222_um", w.w222_m}, {"psf.w220_um", w.w220_m},
                        {"psf.w311_um", w.w311_m}}) {
    CheckRange(src, key, v * 1e6, -1000.0, 1000.0);
  }
  CheckRange(src, "psf.obscuration", lens_.obscuration, 0.0, 0.9);
  CheckRange(src, "psf.vignetting", lens_.vignetting, 0.0, 1.0);
  STARSIM_CHECK(options_.wavelengths_per_channel >= 5 && options_.field_nodes >= 2 && options_.azimuth_nodes >= 2 &&
                options_.core_field_nodes >= 2 && options_.core_azimuth_nodes >= 2 &&
                !options_.colour_bv.empty() && options_.colour_bv.size() <= kMaxColours);
  const Eigen::Vector2d c = camera.principal_point_px();
  if (!camera.distortion().is_identity()) distortion_ = camera.distortion();
  cx_px_ = c.x();
  cy_px_ = c.y();
  corner_px_ = 0.0;
  for (double x : {0.0, static_cast<double>(camera.params().width_px)}) {
    for (double y : {0.0, static_cast<double>(camera.params().height_px)}) corner_px_ = std::max(corner_px_, std::hypot(x - cx_px_, y - cy_px_));
  }
}

// Wavelength nodes: K equal-electron bins of each channel's band for a
// solar-colour star; each bin's node is its electron-weighted mean λ.
void SeidelPsf::ChooseWavelengths(const QuantumEfficiency& qe) {
  const int K = options_.wavelengths_per_channel;
  const Spectrum solar = StarPhotonIrradiance(0.0, kSolarBv);
  std::array<std::vector<std::pair<int, int>>, 3> bins;  // grid index ranges [begin, end)
  for (int ch = 0; ch < 3; ++ch) {
    std::vector<double> e(WavelengthGrid::kCount);
    double total = 0;
    for (int i = 0; i < WavelengthGrid::kCount; ++i) total += (e[i] = solar[i] * qe.channel[ch][i]);
    if (!(total > 0)) throw InputError(options_.source, "detector.qe", "a colour channel has no response", std::to_string(ch), "QE > 0 somewhere in 300–1100 nm");
    int begin = 0;
    double cum = 0;
    info_.wavelength_nm[ch].clear();
    for (int k = 0; k < K; ++k) {
      int end = begin;
      const double target = total * (k + 1) / K;
      while (end < WavelengthGrid::kCount && (k == K - 1 || cum + e[end] <= target)) cum += e[end++];
      if (end == begin) end = begin + 1, cum += e[begin];
      double sw = 0, swl = 0;
      for (int i = begin; i < end; ++i) sw += e[i], swl += e[i] * WavelengthGrid::WavelengthNm(i);
      const double lambda_nm = sw > 0 ? swl / sw : WavelengthGrid::WavelengthNm((begin + end) / 2);
      bins[ch].push_back({begin, end});
      info_.wavelength_nm[ch].push_back(lambda_nm);
      info_.weight_solar[ch].push_back(sw / total);
      begin = end;
    }
    colour_weights_[ch].clear();
    for (double bv : options_.colour_bv) {
      const Spectrum star = StarPhotonIrradiance(0.0, bv);
      std::vector<double> wk(K, 0.0);
      double sum = 0;
      for (int k = 0; k < K; ++k) {
        for (int i = bins[ch][k].first; i < bins[ch][k].second; ++i) wk[k] += star[i] * qe.channel[ch][i];
        sum += wk[k];
      }
      for (double& x : wk) x /= sum;
      colour_weights_[ch].push_back(wk);
    }
  }
}

namespace {

// Rejects aberrations whose ray error does not fit the largest grid, naming
// the coefficient that dominates it with the range it alone could take:
// |W| ≤ r_max pitch / (2 F# |∂(basis)/∂ρ|max).
[[noreturn]] void ThrowTooLarge(const std::string& src, const SeidelCoefficients& w, double h, int s, int window_max,
                                double blur_px, double pitch_m, double f_number) {
  struct Part {
    const char* key;
    double value_m, slope;  // the basis' largest pupil slope
  };
  const std::array<Part, 5> parts = {{{"psf.w020_um", w.w020_m, 2.0},
                                      {"psf.w040_um", w.w040_m, 4.0},
                                      {"psf.w131_um", w.w131_m, 3.0 * h},
                                      {"psf.w222_um", w.w222_m, 2.0 * h * h},
                                      {"psf.w220_um", w.w220_m, 2.0 * h * h}}};
  const auto worst = std::max_element(parts.begin(), parts.end(), [](const Part& x, const Part& y) {
    return std::fabs(x.value_m) * x.slope < std::fabs(y.value_m) * y.slope;
  });
  const double max_blur_px = 0.5 * (kMaxGridN / s - 12) - 2 - (window_max - blur_px);
  const double limit_um = std::floor(max_blur_px * pitch_m / (2.0 * f_number * worst->slope) * 1e6 * 100) / 100;
  throw InputError(src, worst->key,
                   "aberrations too large for the Fourier sampling (geometric blur radius " +
                       Short(blur_px) + " px > " + Short(std::floor(max_blur_px)) + " px)",
                   Short(worst->value_m * 1e6),
                   "|value| <= " + Short(limit_um) + " with the other coefficients at zero, at this pitch and F-number");
}

}  // namespace

// Sampling, window and grid; returns the FFT size M.
int SeidelPsf::ChooseSampling() {
  const int K = options_.wavelengths_per_channel;
  double lambda_min_nm = 1e9, lambda_max_nm = 0;
  for (int ch = 0; ch < 3; ++ch) {
    for (double lambda_nm : info_.wavelength_nm[ch]) {
      lambda_min_nm = std::min(lambda_min_nm, lambda_nm);
      lambda_max_nm = std::max(lambda_max_nm, lambda_nm);
    }
  }
  // Sampling: dx = pitch / s with Q = λ_min F# / dx ≥ 2; s even so the
  // pixel-corner offset falls on a sample.
  int s = static_cast<int>(std::ceil(2.0 * pitch_m_ / (lambda_min_nm * 1e-9 * f_number_) - 1e-9));
  s = std::max(2, s + (s % 2));
  const double dx_m = pitch_m_ / s;
  info_.samples_per_pixel = s;
  info_.q_min = lambda_min_nm * 1e-9 * f_number_ / dx_m;
  // Window: the geometric blur plus the diffraction halo. A hard-edged pupil's
  // halo falls as r⁻³, so the light outside a square of half-width r is
  // 0.9 · 2λF#/(π² r) (the Airy asymptote 1 − EE = 2λF#/(π² r), times
  // 5.657/2π for a square); with min_enclosed = 0.995 that is ≈ 18 px in G.
  // The halo is linear in λ, so the channel's electron-weighted mean λ holds.
  info_.h_max = 1.05;
  for (int iter = 0; iter < 2; ++iter) {
    const double blur_px = 2.0 * f_number_ * MaxWavefrontSlopeM(lens_.w, info_.h_max) / pitch_m_;
    info_.blur_radius_max_px = blur_px;
    for (int ch = 0; ch < 3; ++ch) {
      double mean_nm = 0;
      for (int k = 0; k < K; ++k) mean_nm += info_.weight_solar[ch][k] * info_.wavelength_nm[ch][k];
      const double halo_px = 0.9 * 2.0 / (M_PI * M_PI) * mean_nm * 1e-9 * f_number_ / ((1.0 - options_.min_enclosed) * pitch_m_);
      info_.window_half_px[ch] = static_cast<int>(std::ceil(blur_px + halo_px));
    }
    const int w_max = *std::max_element(info_.window_half_px.begin(), info_.window_half_px.end());
    info_.h_max = 1.0 + (w_max + 2.0) / corner_px_;
  }
  const double blur_px = info_.blur_radius_max_px;
  const int window_max = *std::max_element(info_.window_half_px.begin(), info_.window_half_px.end());
  // The grid holds the window on both sides plus a guard band; the halo beyond
  // half the grid folds back in (like GalSim's folding_threshold).
  const int n = GoodGridSize(s, 2 * (window_max + 2) + 12);
  if (n > kMaxGridN) ThrowTooLarge(options_.source, lens_.w, info_.h_max, s, window_max, blur_px, pitch_m_, f_number_);
  info_.grid_n = n;
  info_.pupil_samples_min = n * dx_m / (lambda_max_nm * 1e-9 * f_number_);
  info_.pupil_samples_max = n * dx_m / (lambda_min_nm * 1e-9 * f_number_);
  for (int ch = 0; ch < 3; ++ch) crop_half_[ch] = info_.window_half_px[ch] + 1;
  core_half_px_ = options_.core_half_px > 0 ? options_.core_half_px : static_cast<int>(std::ceil(blur_px)) + 2;
  core_half_px_ = std::min(core_half_px_, *std::min_element(info_.window_half_px.begin(), info_.window_half_px.end()));
  for (int ch = 0; ch < 3; ++ch) core_crop_[ch] = core_half_px_ + 2;  // + the cubic taps' reach
  info_.enclosed_min.fill(1.0);
  return n;
}

namespace {

// What one field node's ePSF computation reads.
struct NodeInputs {
  const SeidelLens* lens;
  const SeidelTableInfo* info;
  const std::array<std::vector<std::vector<double>>, 3>* colour_weights;  // [c][colour][k]
  const std::array<std::vector<PupilMask>, 3>* masks;  // per channel and λ without vignetting
  double f_number, dx_m;
  int n, s, n_colour;
};

// The rim samples average the aperture over 4 × 4 sub-samples
// (PupilCoverage): the pupil is the aperture convolved with that comb, so the
// light the rim diffracts to x arrives multiplied by the comb's transform
// squared, D(x − ε)² D(y − ε)², D(x) = sin(πx/L) / (4 sin(πx/4L)) (L = n dx,
// the grid period), about the point ε where the rim's rays land: 4% low at
// 8 px, 27% at 22 px for L = 70 px. That is the halo; the core's light comes
// from the pupil's interior, which is not averaged. So the gain 1/(D² D²) is
// applied beyond the geometric blur, ramped in over 3 px from r0 = blur + 1 px
// (where the taper is still < 1%). The rim rays' mean landing point is
// ε = 2 F# ⟨∇W⟩_rim = 2 F# · 2 W131 H, radially (twice coma's centroid shift).
void ApplyEdgeTaperCorrection(int n, int s, double blur_px, double ex_px, double ey_px, float* img) {
  auto d = [&](double k) {  // k in samples from the grid centre
    const double x = M_PI * k / n;
    return std::fabs(x) < 1e-12 ? 1.0 : std::sin(x) / (4 * std::sin(x / 4));
  };
  std::vector<double> gx(n), gy(n);
  for (int i = 0; i < n; ++i) {
    gx[i] = 1.0 / std::pow(d(i - n / 2 - ex_px * s), 2);
    gy[i] = 1.0 / std::pow(d(i - n / 2 - ey_px * s), 2);
  }
  const double r0 = blur_px + 1, ramp = 3;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double r = std::hypot(i - n / 2, j - n / 2) / s;
      if (r <= r0) continue;
      const double t = std::min((r - r0) / ramp, 1.0);
      img[static_cast<size_t>(j) * n + i] *= static_cast<float>(1.0 + t * t * (3 - 2 * t) * (gx[i] * gy[j] - 1.0));
    }
  }
}

// Light inside the window for a star on a pixel corner: the pixels centred
// at ±(i + 0.5) px cover exactly [−W, W]², the least any star position's
// window covers.
double CornerWindowCapture(const float* img, int n, int s, int r) {
  const int c0 = n / 2 + s / 2;
  double sum = 0;
  for (int j = -r; j < r; ++j) {
    for (int i = -r; i < r; ++i) sum += img[static_cast<size_t>(c0 + j * s) * n + (c0 + i * s)];
  }
  return sum;
}

// Polyphase layout: for each sub-pixel phase (pu, pv) the ePSF at
// whole-pixel steps, so a stamp reads contiguous rows.
void LayoutPolyphase(const float* img, int n, int s, int P, std::vector<float>& table) {
  const int np = 2 * P + 1;
  table.assign(static_cast<size_t>(s) * s * np * np + kTablePad, 0.0f);  // padded: AccumulateTaps' last block
  for (int pv = 0; pv < s; ++pv) {
    for (int pu = 0; pu < s; ++pu) {
      float* dst = table.data() + static_cast<size_t>(pv * s + pu) * np * np;
      for (int V = 0; V < np; ++V) {
        const size_t row = static_cast<size_t>(n / 2 + (V - P) * s + pv) * n;
        for (int U = 0; U < np; ++U) dst[V * np + U] = img[row + n / 2 + (U - P) * s + pu];
      }
    }
  }
}

// One field point (h, θ): per channel the colour-weighted polychromatic PSF,
// its ePSF, the window capture and the polyphase tables.
void ComputeNode(const NodeInputs& in, double h, double theta, const std::array<int, 3>& crop_half, bool spline, FftWorkspace& ws,
                 std::vector<float>& poly, std::array<std::vector<std::vector<float>>, 3>& epsf,
                 std::array<std::vector<double>, 3>& captured) {
  const int K = static_cast<int>(in.info->wavelength_nm[0].size()), n = in.n, n_colour = in.n_colour;
  const SeidelLens& lens = *in.lens;
  for (int ch = 0; ch < 3; ++ch) {
    std::fill(poly.begin(), poly.end(), 0.0);
    for (int k = 0; k < K; ++k) {
      const double lambda_m = in.info->wavelength_nm[ch][k] * 1e-9;
      // Without vignetting the aperture is the same at every field point.
      const PupilMask local = lens.vignetting > 0 ? MakePupilMask(lens, h, std::cos(theta), std::sin(theta), lambda_m,
                                                                  in.f_number, in.dx_m, n)
                                                  : PupilMask{};
      const PupilMask& mask = lens.vignetting > 0 ? local : (*in.masks)[ch][k];
      FillPupil(mask, lens.w, h, std::cos(theta), std::sin(theta), lambda_m, false, ws);
      ws.Transform(mask.row_begin, mask.row_end);
      std::array<double, kMaxColours> weight{};
      std::array<float*, kMaxColours> out{};
      for (int b = 0; b < n_colour; ++b) {
        weight[b] = (*in.colour_weights)[ch][b][k] / mask.norm;
        out[b] = poly.data() + static_cast<size_t>(b) * n * n;
      }
      AccumulateIntensity(ws, weight, n_colour, out);
    }
    epsf[ch].resize(n_colour);
    captured[ch].assign(n_colour, 0.0);
    for (int b = 0; b < n_colour; ++b) {
      float* img = poly.data() + static_cast<size_t>(b) * n * n;
      const double rim_px = 2 * in.f_number * 2 * lens.w.w131_m * h / (in.dx_m * in.s);
      ApplyEdgeTaperCorrection(n, in.s, in.info->blur_radius_max_px, rim_px * std::cos(theta), rim_px * std::sin(theta), img);
      ConvolvePixelBox(in.s, ws, img, spline);
      if (!spline) captured[ch][b] = CornerWindowCapture(img, n, in.s, in.info->window_half_px[ch]);
      LayoutPolyphase(img, n, in.s, crop_half[ch], epsf[ch][b]);
    }
  }
}

}  // namespace

// Field nodes, in parallel: the window table (H = 0 once, then NT azimuths
// at each further H; full window, read bilinearly) and the core table (a
// finer (H, θ) grid with one node beyond each edge, ±core px, read by
// Catmull–Rom in field and phase).
void SeidelPsf::BuildFieldNodes(int n) {
  const int K = options_.wavelengths_per_channel, s = info_.samples_per_pixel;
  const double dx_m = pitch_m_ / s;
  const int NH = options_.field_nodes, NT = options_.azimuth_nodes;
  h_step_ = info_.h_max / (NH - 1);
  theta_step_ = (M_PI / 4) / (NT - 1);
  const int node_count = 1 + (NH - 1) * NT;
  nodes_.assign(node_count, Node{});
  core_h_step_ = info_.h_max / (options_.core_field_nodes - 1);
  core_theta_step_ = (M_PI / 4) / (options_.core_azimuth_nodes - 1);
  core_nh_ = options_.core_field_nodes + 2, core_nt_ = options_.core_azimuth_nodes + 2;
  core_nodes_.assign(static_cast<size_t>(core_nh_) * core_nt_, Node{});
  const int n_colour = static_cast<int>(options_.colour_bv.size());
  // Per node, channel, colour: captured fraction of the window.
  std::vector<std::array<std::vector<double>, 3>> captured(node_count);
  std::array<std::vector<PupilMask>, 3> masks;
  if (lens_.vignetting == 0) {
    for (int ch = 0; ch < 3; ++ch) {
      for (int k = 0; k < K; ++k) masks[ch].push_back(MakePupilMask(lens_, 0, 1, 0, info_.wavelength_nm[ch][k] * 1e-9, f_number_, dx_m, n));
    }
  }
  const NodeInputs in{&lens_, &info_, &colour_weights_, &masks, f_number_, dx_m, n, s, n_colour};
  // Core nodes at H = 0 are all one PSF: computed once (the first), copied after.
  const int core_jobs = (core_nh_ - 1) * core_nt_ + 1;
  // One workspace per worker, reused across chunks (allocation faults pages in).
  std::mutex pool_mutex;
  std::vector<std::unique_ptr<FftWorkspace>> pool;
  ParallelFor(node_count + core_jobs, ResolveThreadCount(options_.threads), [&](int64_t begin, int64_t end) {
    std::unique_ptr<FftWorkspace> owned;
    {
      std::lock_guard<std::mutex> lock(pool_mutex);
      if (!pool.empty()) owned = std::move(pool.back()), pool.pop_back();
    }
    if (!owned) owned = std::make_unique<FftWorkspace>(n);
    std::vector<float> poly(static_cast<size_t>(n_colour) * n * n);
    std::array<std::vector<double>, 3> unused;
    for (int64_t job = begin; job < end; ++job) {
      if (job < node_count) {
        const int hi = job == 0 ? 0 : 1 + static_cast<int>((job - 1) / NT);
        const int ti = job == 0 ? 0 : static_cast<int>((job - 1) % NT);
        ComputeNode(in, hi * h_step_, ti * theta_step_, crop_half_, false, *owned, poly, nodes_[job].epsf, captured[job]);
        continue;
      }
      // Core job q: q = 0 is H = 0; then rows H = −1, 1, 2, … steps (skipping 0).
      const int q = static_cast<int>(job - node_count);
      const int row = q == 0 ? 1 : (q - 1) / core_nt_ + (q - 1 >= core_nt_ ? 1 : 0);
      const int col = q == 0 ? 1 : (q - 1) % core_nt_;
      ComputeNode(in, (row - 1) * core_h_step_, (col - 1) * core_theta_step_, core_crop_, true, *owned, poly,
                  core_nodes_[static_cast<size_t>(row) * core_nt_ + col].epsf, unused);
    }
    std::lock_guard<std::mutex> lock(pool_mutex);
    pool.push_back(std::move(owned));
  });
  for (int col = 0; col < core_nt_; ++col) {
    if (col != 1) core_nodes_[static_cast<size_t>(core_nt_) + col] = core_nodes_[static_cast<size_t>(core_nt_) + 1];
  }
  info_.ffts = (node_count + core_jobs) * 3 * (K + 2 * n_colour);

  for (int ch = 0; ch < 3; ++ch) {
    for (int node = 0; node < node_count; ++node) {
      for (int b = 0; b < n_colour; ++b) info_.enclosed_min[ch] = std::min(info_.enclosed_min[ch], captured[node][ch][b]);
    }
  }
}

Eigen::Vector2d SeidelPsf::IdealFromChief(double x_px, double y_px) const {
  const Eigen::Vector2d chief(x_px, y_px);
  return distortion_ ? distortion_->IdealFromDistorted(chief) : chief;
}

double SeidelPsf::FieldHeight(double x_px, double y_px) const {
  const Eigen::Vector2d ideal = IdealFromChief(x_px, y_px);
  return std::hypot(ideal.x() - cx_px_, ideal.y() - cy_px_) / corner_px_;
}

double SeidelPsf::SupportRadiusPx() const {
  return *std::max_element(info_.window_half_px.begin(), info_.window_half_px.end()) + 1.0;
}

PsfStamp SeidelPsf::Render(double x_px, double y_px, int channel) const {
  return RenderStar(x_px, y_px, channel, kSolarBv);
}

namespace {

constexpr int kBlock = 16;

// acc[k] = Σ_t w[t] · ptr[t][offset ± k]: the stamp's inner loop. Cloned for
// wider vectors; every clone does the same float operations per element in
// the same order (no FMA: -ffp-contract=off), so stamps are bit-identical
// whichever the CPU picks.
__attribute__((target_clones("avx512f", "avx2", "default")))
void AccumulateTaps(const float* const* ptr, const float* wt, int taps, long offset, int inner_sign, int inner_n,
                    float* __restrict acc) {
  // A mirrored row (inner_sign < 0) is accumulated forwards from its far end
  // into acc reversed, then flipped. Blocks of 16 elements stay in registers
  // across the taps. Every element gets the same operations in the same
  // order as a plain loop over taps (bit-identical), but the code vectorises.
  // The last block runs whole, past the row (acc holds a multiple of kBlock;
  // the tables are padded by kTablePad floats), and its extra values are dropped.
  const long start = offset + (inner_sign > 0 ? 0 : -(inner_n - 1));
  for (int k0 = 0; k0 < inner_n; k0 += kBlock) {
    float a[kBlock] = {};
    for (int t = 0; t < taps; ++t) {
      const float* p = ptr[t] + start + k0;
      const float w = wt[t];
      for (int j = 0; j < kBlock; ++j) a[j] += w * p[j];
    }
    for (int j = 0; j < kBlock; ++j) acc[k0 + j] = a[j];
  }
  if (inner_sign < 0) std::reverse(acc, acc + inner_n);
}

}  // namespace

namespace {

// Cubic B-spline weights of the coefficients at −1, 0, 1, 2 for a point
// t ∈ [0, 1) past sample 0 (the coefficients are prefiltered, so the spline
// interpolates the samples).
std::array<double, 4> BSpline(double t) {
  const double t2 = t * t, t3 = t2 * t, u = 1 - t;
  return {u * u * u / 6, (3 * t3 - 6 * t2 + 4) / 6, (-3 * t3 + 3 * t2 + 3 * t + 1) / 6, t3 / 6};
}

// Catmull–Rom weights of the samples at −1, 0, 1, 2 for a point t ∈ [0, 1)
// past sample 0: cubic, interpolating, exact for quadratics.
std::array<double, 4> CatmullRom(double t) {
  const double t2 = t * t, t3 = t2 * t;
  return {0.5 * (-t3 + 2 * t2 - t), 0.5 * (3 * t3 - 5 * t2 + 2), 0.5 * (-3 * t3 + 4 * t2 + t), 0.5 * (t3 - t2)};
}

}  // namespace

// Where a star's stamp reads the tables: the octant fold and the table
// coordinates of stamp pixel (0, 0).
struct SeidelPsf::StampFrame {
  int sx, sy;
  bool swap;
  double h, theta;
  int ui, uj, vi, vj;  // whole-pixel steps of (U, V) per stamp column i and row j
};

SeidelPsf::StampFrame SeidelPsf::FrameOf(double x_px, double y_px) const {
  // Hopkins' H is paraxial: the field point is the ideal (pinhole) image,
  // the stamp sits on the chief ray (which the distortion, W311 included, moved).
  // Folded into the octant 0 ≤ θ ≤ 45° by the square's symmetry (mirror x,
  // mirror y, swap x↔y): PSF_f(d) = PSF_{g f}(g d) for each such g, since
  // both the lens and the pixel box are invariant under it.
  const Eigen::Vector2d ideal = IdealFromChief(x_px, y_px);
  const double fx = ideal.x() - cx_px_, fy = ideal.y() - cy_px_;
  StampFrame f;
  f.sx = fx < 0 ? -1 : 1, f.sy = fy < 0 ? -1 : 1;
  const double ax = std::fabs(fx), ay = std::fabs(fy);
  f.swap = ay > ax;
  f.h = std::min(std::hypot(fx, fy) / corner_px_, info_.h_max);
  f.theta = (ax == 0 && ay == 0) ? 0.0 : std::atan2(std::min(ax, ay), std::max(ax, ay));
  f.ui = f.swap ? 0 : f.sx, f.uj = f.swap ? f.sy : 0, f.vi = f.swap ? f.sx : 0, f.vj = f.swap ? 0 : f.sy;
  return f;
}

// Adds the taps of one table (node weight w) for a region whose first pixel
// (i0, j0) sits at detector offset (dx, dy) from the chief ray: the phase
// interpolation is bilinear (order 2) or the cubic B-spline of prefiltered
// coefficients (order 4).
void SeidelPsf::AddTaps(const StampFrame& f, const float* table, int P, double w, double dx, double dy, int order,
                        TapList* taps) const {
  const int s = info_.samples_per_pixel, np = 2 * P + 1;
  const double gx = f.sx * dx, gy = f.sy * dy;
  const double u0 = (f.swap ? gy : gx) * s, v0 = (f.swap ? gx : gy) * s;
  const int iu = static_cast<int>(std::floor(u0)), iv = static_cast<int>(std::floor(v0));
  const double fu = u0 - iu, fv = v0 - iv;
  const std::array<double, 4> cu = order == 4 ? BSpline(fu) : std::array<double, 4>{0, 1 - fu, fu, 0};
  const std::array<double, 4> cv = order == 4 ? BSpline(fv) : std::array<double, 4>{0, 1 - fv, fv, 0};
  for (int b = 0; b < 4; ++b) {
    for (int a = 0; a < 4; ++a) {
      const double wt = w * cu[a] * cv[b];
      if (wt == 0.0) continue;
      const int uu = iu + a - 1, vv = iv + b - 1;
      const int pu = ((uu % s) + s) % s, pv = ((vv % s) + s) % s;
      const int U0 = (uu - pu) / s + P, V0 = (vv - pv) / s + P;
      taps->ptr.push_back(table + static_cast<size_t>(pv * s + pu) * np * np + V0 * np + U0);
      taps->wt.push_back(static_cast<float>(wt));
    }
  }
}

// Writes the region [i0, i0 + w) × [j0, j0 + h) of the stamp from the taps.
// The loop runs along the table's rows (contiguous, stride ±1): along the
// stamp's columns without the diagonal swap, down its rows with it.
void SeidelPsf::FillRegion(const StampFrame& f, const TapList& taps, int np, int i0, int j0, int w, int h,
                           PsfStamp* stamp) const {
  const int outer_n = f.swap ? w : h, inner_n = f.swap ? h : w;
  const long outer_step = f.swap ? static_cast<long>(f.vi) * np : static_cast<long>(f.vj) * np;
  const int inner_sign = f.swap ? f.uj : f.ui;
  std::vector<float> acc((inner_n + kBlock - 1) / kBlock * kBlock);
  for (int o = 0; o < outer_n; ++o) {
    AccumulateTaps(taps.ptr.data(), taps.wt.data(), static_cast<int>(taps.ptr.size()), o * outer_step, inner_sign,
                   inner_n, acc.data());
    double* out = stamp->fraction.data();
    if (!f.swap) {
      std::copy_n(acc.begin(), inner_n, out + static_cast<size_t>(j0 + o) * stamp->width + i0);
    } else {
      for (int k = 0; k < inner_n; ++k) out[static_cast<size_t>(j0 + k) * stamp->width + i0 + o] = acc[k];
    }
  }
}

SampledEpsf SeidelPsf::LocalEpsf(double x_px, double y_px, double b_v, double half_px) const {
  const StampFrame f = FrameOf(x_px, y_px);
  int colour = 0;
  for (int b = 1; b < static_cast<int>(options_.colour_bv.size()); ++b) {
    if (std::fabs(b_v - options_.colour_bv[b]) < std::fabs(b_v - options_.colour_bv[colour])) colour = b;
  }
  const int s = info_.samples_per_pixel;
  const int ck = std::min(static_cast<int>(f.h / core_h_step_), core_nh_ - 4);
  const std::array<double, 4> wh = CatmullRom(std::clamp(f.h / core_h_step_ - ck, 0.0, 1.0));
  const int ct = std::min(static_cast<int>(f.theta / core_theta_step_), core_nt_ - 4);
  const std::array<double, 4> wth = CatmullRom(std::clamp(f.theta / core_theta_step_ - ct, 0.0, 1.0));
  SampledEpsf e;
  e.samples_per_px = s;
  for (int c = 0; c < 3; ++c) {
    const int P = core_crop_[c], np = 2 * P + 1;
    // Table fine offsets u ∈ [−P s, (P + 1) s − 1] exist; keep the grid symmetric.
    const int H = std::min(static_cast<int>(std::ceil(half_px * s)) + 2, P * s);
    e.half_samples = H;
    const int n = 2 * H + 1;
    // Detector fine offset (i − H, j − H) → table offset g d = (u, v); the
    // polyphase index (pv s + pu) np² + V np + U splits into a part from u
    // and one from v, each a function of i or of j alone.
    auto u_part = [&](int u) { const int pu = ((u % s) + s) % s; return pu * np * np + (u - pu) / s + P; };
    auto v_part = [&](int v) { const int pv = ((v % s) + s) % s; return pv * s * np * np + ((v - pv) / s + P) * np; };
    std::vector<int> col(n), row(n);
    for (int k = 0; k < n; ++k) {
      const int gx = f.sx * (k - H), gy = f.sy * (k - H);
      col[k] = f.swap ? v_part(gx) : u_part(gx);
      row[k] = f.swap ? u_part(gy) : v_part(gy);
    }
    std::vector<float> acc(static_cast<size_t>(n) * n, 0.0f);
    for (int b = 0; b < 4; ++b) {
      for (int a = 0; a < 4; ++a) {
        const float w = static_cast<float>(wh[b] * wth[a]);
        if (w == 0.0f) continue;
        const float* table = core_nodes_[static_cast<size_t>(ck + b) * core_nt_ + (ct + a)].epsf[c][colour].data();
        for (int j = 0; j < n; ++j) {
          const float* t = table + row[j];
          float* out = acc.data() + static_cast<size_t>(j) * n;
          for (int i = 0; i < n; ++i) out[i] += w * t[col[i]];
        }
      }
    }
    e.coeff[c] = std::move(acc);
  }
  return e;
}

PsfStamp SeidelPsf::RenderStar(double x_px, double y_px, int channel, double b_v) const {
  const int half = info_.window_half_px[channel];
  const StampFrame f = FrameOf(x_px, y_px);
  int colour = 0;
  for (int b = 1; b < static_cast<int>(options_.colour_bv.size()); ++b) {
    if (std::fabs(b_v - options_.colour_bv[b]) < std::fabs(b_v - options_.colour_bv[colour])) colour = b;
  }
  PsfStamp stamp;
  stamp.x0 = static_cast<int>(std::floor(x_px - half));
  stamp.y0 = static_cast<int>(std::floor(y_px - half));
  stamp.width = static_cast<int>(std::floor(x_px + half)) - stamp.x0 + 1;
  stamp.height = static_cast<int>(std::floor(y_px + half)) - stamp.y0 + 1;
  stamp.fraction.assign(static_cast<size_t>(stamp.width) * stamp.height, 0.0);

  // The window: bilinear over the 4 surrounding (H, θ) nodes and in phase.
  const int NH = options_.field_nodes, NT = options_.azimuth_nodes;
  const int hk = std::min(static_cast<int>(f.h / h_step_), NH - 2);
  const double th = std::clamp(f.h / h_step_ - hk, 0.0, 1.0);
  const int tk = std::min(static_cast<int>(f.theta / theta_step_), NT - 2);
  const double tt = std::clamp(f.theta / theta_step_ - tk, 0.0, 1.0);
  const double dx0 = stamp.x0 + 0.5 - x_px, dy0 = stamp.y0 + 0.5 - y_px;
  TapList taps;
  taps.ptr.reserve(256), taps.wt.reserve(256);
  const std::array<std::pair<int, double>, 4> node_w = {{{NodeIndex(hk, tk), (1 - th) * (1 - tt)},
                                                          {NodeIndex(hk, tk + 1), (1 - th) * tt},
                                                          {NodeIndex(hk + 1, tk), th * (1 - tt)},
                                                          {NodeIndex(hk + 1, tk + 1), th * tt}}};
  for (const auto& [idx, wt] : node_w) {
    if (wt != 0.0) AddTaps(f, nodes_[idx].epsf[channel][colour].data(), crop_half_[channel], wt, dx0, dy0, 2, &taps);
  }
  FillRegion(f, taps, 2 * crop_half_[channel] + 1, 0, 0, stamp.width, stamp.height, &stamp);

  // The core (±core px about the chief ray): Catmull–Rom over 4 × 4 core
  // nodes and in phase, overwriting the window's values there.
  const int core = core_half_px_;
  const int i0 = static_cast<int>(std::ceil(x_px - 0.5 - core)) - stamp.x0;
  const int j0 = static_cast<int>(std::ceil(y_px - 0.5 - core)) - stamp.y0;
  const int i1 = static_cast<int>(std::floor(x_px - 0.5 + core)) - stamp.x0;
  const int j1 = static_cast<int>(std::floor(y_px - 0.5 + core)) - stamp.y0;
  const int ck = std::min(static_cast<int>(f.h / core_h_step_), core_nh_ - 4);
  const std::array<double, 4> wh = CatmullRom(std::clamp(f.h / core_h_step_ - ck, 0.0, 1.0));
  const int ct = std::min(static_cast<int>(f.theta / core_theta_step_), core_nt_ - 4);
  const std::array<double, 4> wth = CatmullRom(std::clamp(f.theta / core_theta_step_ - ct, 0.0, 1.0));
  taps.ptr.clear(), taps.wt.clear();
  const double cdx = stamp.x0 + i0 + 0.5 - x_px, cdy = stamp.y0 + j0 + 0.5 - y_px;
  for (int b = 0; b < 4; ++b) {
    for (int a = 0; a < 4; ++a) {
      const double wt = wh[b] * wth[a];
      if (wt == 0.0) continue;
      // Stored rows/columns start one node before H = 0 and θ = 0.
      const Node& node = core_nodes_[static_cast<size_t>(ck + b) * core_nt_ + (ct + a)];
      AddTaps(f, node.epsf[channel][colour].data(), core_crop_[channel], wt, cdx, cdy, 4, &taps);
    }
  }
  FillRegion(f, taps, 2 * core_crop_[channel] + 1, i0, j0, i1 - i0 + 1, j1 - j0 + 1, &stamp);
  return stamp;
}

}  // namespace starsim::optics
