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

constexpr double kSolarBv = 0.65;
// Largest FFT the table build accepts; beyond it the aberrations are rejected.
constexpr int kMaxGridN = 2048;
constexpr size_t kMaxColours = 8;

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
  double norm = 0.0;
  for (int j = centre - reach; j <= centre + reach; ++j) {
    const double py = (j - centre) / radius;
    for (int i = centre - reach; i <= centre + reach; ++i) {
      const double px = (i - centre) / radius;
      const PupilSample cov = PupilCoverage(lens.obscuration, px, py, hw, vx, vy);
      norm += cov.disc * cov.disc;
      if (cov.clear == 0.0) continue;
      m.index.push_back(j * n + i);
      // (−1)^(i+j) moves the chief ray from sample 0 to the grid centre (n/2, n/2).
      m.amplitude.push_back(static_cast<float>(((i + j) % 2 ? -1.0 : 1.0) * cov.clear));
      m.px.push_back(static_cast<float>(px));
      m.py.push_back(static_cast<float>(py));
    }
  }
  m.norm = norm * n * n;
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
void ConvolvePixelBox(int samples_per_pixel, FftWorkspace& ws, float* image) {
  const int n = ws.n;
  std::copy_n(image, static_cast<size_t>(n) * n, ws.real);
  fftwf_execute_dft_r2c(ws.r2c, ws.real, ws.spectrum);
  std::vector<double> tx(n / 2 + 1), ty(n);
  auto sinc = [&](int k) {
    const double x = M_PI * k * samples_per_pixel / n;
    return k == 0 ? 1.0 : std::sin(x) / x;
  };
  for (int k = 0; k <= n / 2; ++k) tx[k] = sinc(k);
  for (int k = 0; k < n; ++k) ty[k] = sinc(k <= n / 2 ? k : k - n);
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
                !options_.colour_bv.empty() && options_.colour_bv.size() <= kMaxColours);
  const Eigen::Vector2d c = camera.principal_point_px();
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
  std::array<int, 3> crop_half;
  double f_number, dx_m;
  int n, s, n_colour;
};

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
  table.resize(static_cast<size_t>(s) * s * np * np);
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
void ComputeNode(const NodeInputs& in, double h, double theta, FftWorkspace& ws, std::vector<float>& poly,
                 std::array<std::vector<std::vector<float>>, 3>& epsf, std::array<std::vector<double>, 3>& captured) {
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
      ConvolvePixelBox(in.s, ws, img);
      captured[ch][b] = CornerWindowCapture(img, n, in.s, in.info->window_half_px[ch]);
      LayoutPolyphase(img, n, in.s, in.crop_half[ch], epsf[ch][b]);
    }
  }
}

}  // namespace

// Field nodes: H = 0 (one node) and NT azimuths at each further H, in parallel.
void SeidelPsf::BuildFieldNodes(int n) {
  const int K = options_.wavelengths_per_channel, s = info_.samples_per_pixel;
  const double dx_m = pitch_m_ / s;
  const int NH = options_.field_nodes, NT = options_.azimuth_nodes;
  h_step_ = info_.h_max / (NH - 1);
  theta_step_ = (M_PI / 4) / (NT - 1);
  const int node_count = 1 + (NH - 1) * NT;
  nodes_.assign(node_count, Node{});
  const int n_colour = static_cast<int>(options_.colour_bv.size());
  // Per node, channel, colour: captured fraction of the window.
  std::vector<std::array<std::vector<double>, 3>> captured(node_count);
  std::array<std::vector<PupilMask>, 3> masks;
  if (lens_.vignetting == 0) {
    for (int ch = 0; ch < 3; ++ch) {
      for (int k = 0; k < K; ++k) masks[ch].push_back(MakePupilMask(lens_, 0, 1, 0, info_.wavelength_nm[ch][k] * 1e-9, f_number_, dx_m, n));
    }
  }
  const NodeInputs in{&lens_, &info_, &colour_weights_, &masks, crop_half_, f_number_, dx_m, n, s, n_colour};
  // One workspace per worker, reused across chunks (allocation faults pages in).
  std::mutex pool_mutex;
  std::vector<std::unique_ptr<FftWorkspace>> pool;
  ParallelFor(node_count, ResolveThreadCount(options_.threads), [&](int64_t begin, int64_t end) {
    std::unique_ptr<FftWorkspace> owned;
    {
      std::lock_guard<std::mutex> lock(pool_mutex);
      if (!pool.empty()) owned = std::move(pool.back()), pool.pop_back();
    }
    if (!owned) owned = std::make_unique<FftWorkspace>(n);
    std::vector<float> poly(static_cast<size_t>(n_colour) * n * n);
    for (int64_t node = begin; node < end; ++node) {
      const int hi = node == 0 ? 0 : 1 + static_cast<int>((node - 1) / NT);
      const int ti = node == 0 ? 0 : static_cast<int>((node - 1) % NT);
      ComputeNode(in, hi * h_step_, ti * theta_step_, *owned, poly, nodes_[node].epsf, captured[node]);
    }
    std::lock_guard<std::mutex> lock(pool_mutex);
    pool.push_back(std::move(owned));
  });
  info_.ffts = node_count * 3 * (K + 2 * n_colour);

  for (int ch = 0; ch < 3; ++ch) {
    for (int node = 0; node < node_count; ++node) {
      for (int b = 0; b < n_colour; ++b) info_.enclosed_min[ch] = std::min(info_.enclosed_min[ch], captured[node][ch][b]);
    }
  }
}

double SeidelPsf::FieldHeight(double x_px, double y_px) const {
  return std::hypot(x_px - cx_px_, y_px - cy_px_) / corner_px_;
}

double SeidelPsf::SupportRadiusPx() const {
  return *std::max_element(info_.window_half_px.begin(), info_.window_half_px.end()) + 1.0;
}

PsfStamp SeidelPsf::Render(double x_px, double y_px, int channel) const {
  return RenderStar(x_px, y_px, channel, kSolarBv);
}

namespace {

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
  const long start = offset + (inner_sign > 0 ? 0 : -(inner_n - 1));
  constexpr int kBlock = 16;
  int k0 = 0;
  for (; k0 + kBlock <= inner_n; k0 += kBlock) {
    float a[kBlock] = {};
    for (int t = 0; t < taps; ++t) {
      const float* p = ptr[t] + start + k0;
      const float w = wt[t];
      for (int j = 0; j < kBlock; ++j) a[j] += w * p[j];
    }
    for (int j = 0; j < kBlock; ++j) acc[k0 + j] = a[j];
  }
  for (int k = k0; k < inner_n; ++k) {
    float a = 0.0f;
    for (int t = 0; t < taps; ++t) a += wt[t] * ptr[t][start + k];
    acc[k] = a;
  }
  if (inner_sign < 0) std::reverse(acc, acc + inner_n);
}

}  // namespace

PsfStamp SeidelPsf::RenderStar(double x_px, double y_px, int channel, double b_v) const {
  const int half = info_.window_half_px[channel];
  const int s = info_.samples_per_pixel;
  // Field point, folded into the octant 0 ≤ θ ≤ 45° by the square's symmetry
  // (mirror x, mirror y, swap x↔y): PSF_f(d) = PSF_{g f}(g d) for each such g,
  // since both the lens and the pixel box are invariant under it.
  const double fx = x_px - cx_px_, fy = y_px - cy_px_;
  const int sx = fx < 0 ? -1 : 1, sy = fy < 0 ? -1 : 1;
  const double ax = std::fabs(fx), ay = std::fabs(fy);
  const bool swap = ay > ax;
  const double h = std::min(std::hypot(fx, fy) / corner_px_, info_.h_max);
  const double theta = (ax == 0 && ay == 0) ? 0.0 : std::atan2(std::min(ax, ay), std::max(ax, ay));
  // Bilinear weights over (H, θ) nodes.
  const int NH = options_.field_nodes, NT = options_.azimuth_nodes;
  const int hk = std::min(static_cast<int>(h / h_step_), NH - 2);
  const double th = std::clamp(h / h_step_ - hk, 0.0, 1.0);
  const int tk = std::min(static_cast<int>(theta / theta_step_), NT - 2);
  const double tt = std::clamp(theta / theta_step_ - tk, 0.0, 1.0);
  int colour = 0;
  for (int b = 1; b < static_cast<int>(options_.colour_bv.size()); ++b) {
    if (std::fabs(b_v - options_.colour_bv[b]) < std::fabs(b_v - options_.colour_bv[colour])) colour = b;
  }
  std::array<std::pair<int, double>, 4> node_w = {{{NodeIndex(hk, tk), (1 - th) * (1 - tt)},
                                                    {NodeIndex(hk, tk + 1), (1 - th) * tt},
                                                    {NodeIndex(hk + 1, tk), th * (1 - tt)},
                                                    {NodeIndex(hk + 1, tk + 1), th * tt}}};
  // Merge repeated nodes (all θ share the H = 0 node).
  int n_nodes = 0;
  std::array<std::pair<int, double>, 4> merged;
  for (const auto& [idx, wt] : node_w) {
    if (wt == 0.0) continue;
    bool found = false;
    for (int q = 0; q < n_nodes; ++q) {
      if (merged[q].first == idx) merged[q].second += wt, found = true;
    }
    if (!found) merged[n_nodes++] = {idx, wt};
  }

  PsfStamp stamp;
  stamp.x0 = static_cast<int>(std::floor(x_px - half));
  stamp.y0 = static_cast<int>(std::floor(y_px - half));
  stamp.width = static_cast<int>(std::floor(x_px + half)) - stamp.x0 + 1;
  stamp.height = static_cast<int>(std::floor(y_px + half)) - stamp.y0 + 1;
  stamp.fraction.assign(static_cast<size_t>(stamp.width) * stamp.height, 0.0);

  // Table coordinates (fine samples from the chief ray; u along the table's
  // rows, v down its columns) of a detector offset d: g d · s.
  const double gx0 = sx * (stamp.x0 + 0.5 - x_px), gy0 = sy * (stamp.y0 + 0.5 - y_px);
  const double u0 = (swap ? gy0 : gx0) * s, v0 = (swap ? gx0 : gy0) * s;
  const int iu = static_cast<int>(std::floor(u0)), iv = static_cast<int>(std::floor(v0));
  const double fu = u0 - iu, fv = v0 - iv;
  const int P = crop_half_[channel], np = 2 * P + 1;
  // Whole-pixel steps of (U, V) per stamp column i and row j.
  const int ui = swap ? 0 : sx, uj = swap ? sy : 0, vi = swap ? sx : 0, vj = swap ? 0 : sy;
  // 16 taps: 4 nodes × the bilinear corners (iu + a, iv + b), each a phase
  // table and a start; the same fractional offset for every pixel.
  std::array<const float*, 16> ptr;
  std::array<float, 16> wt;
  int taps = 0;
  for (int q = 0; q < n_nodes; ++q) {
    const float* node_table = nodes_[merged[q].first].epsf[channel][colour].data();
    for (int b = 0; b < 2; ++b) {
      for (int a = 0; a < 2; ++a) {
        const int uu = iu + a, vv = iv + b;
        const int pu = ((uu % s) + s) % s, pv = ((vv % s) + s) % s;
        const int U0 = (uu - pu) / s + P, V0 = (vv - pv) / s + P;
        ptr[taps] = node_table + static_cast<size_t>(pv * s + pu) * np * np + V0 * np + U0;
        wt[taps++] = static_cast<float>(merged[q].second * (a ? fu : 1 - fu) * (b ? fv : 1 - fv));
      }
    }
  }
  // The loop runs along the table's rows (contiguous, stride ±1): along the
  // stamp's columns without the diagonal swap, down its rows with it.
  const int outer_n = swap ? stamp.width : stamp.height, inner_n = swap ? stamp.height : stamp.width;
  const long outer_step = swap ? static_cast<long>(vi) * np : static_cast<long>(vj) * np;
  const int inner_sign = swap ? uj : ui;
  std::vector<float> acc(inner_n);
  for (int o = 0; o < outer_n; ++o) {
    AccumulateTaps(ptr.data(), wt.data(), taps, o * outer_step, inner_sign, inner_n, acc.data());
    if (!swap) {
      std::copy(acc.begin(), acc.end(), stamp.fraction.begin() + static_cast<size_t>(o) * stamp.width);
    } else {
      for (int k = 0; k < inner_n; ++k) stamp.fraction[static_cast<size_t>(k) * stamp.width + o] = acc[k];
    }
  }
  return stamp;
}

}  // namespace starsim::optics
