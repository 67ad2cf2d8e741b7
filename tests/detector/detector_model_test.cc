// Every noise source of the detector chain on its own, against its exact
// statistics (mean, variance, spatial/temporal correlation), and the fixed
// pattern's identity across runs, seeds, threads and windows.
//
// Tolerances are 3–4 standard errors of the statistic for the sample size
// used (stated at each check); seeds are fixed, so the tests are
// deterministic.
#include "detector/detector_model.h"

#include <cmath>
#include <complex>
#include <numeric>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "detector/flicker_noise.h"
#include "detector/frame_sources.h"

namespace starsim::detector {
namespace {

struct Stats {
  double mean = 0, var = 0;
  int64_t n = 0;
};

template <typename T>
Stats Moments(const std::vector<T>& v) {
  Stats s;
  s.n = static_cast<int64_t>(v.size());
  double sum = 0, sum2 = 0;
  for (T x : v) sum += static_cast<double>(x);
  s.mean = sum / static_cast<double>(s.n);
  for (T x : v) sum2 += (static_cast<double>(x) - s.mean) * (static_cast<double>(x) - s.mean);
  s.var = sum2 / static_cast<double>(s.n - 1);
  return s;
}

// A sensor with every noise source off: tests switch on one at a time.
DetectorParams Quiet() {
  DetectorParams p = DetectorParams{}.WithoutFixedPattern();
  p.read_noise_e = 0;
  p.dark_current_e_per_s = 0;
  p.gain_dn_per_e = 1.0;
  p.black_level_dn = 100;
  p.full_well_e = 60000;
  p.adc_bits = 16;
  return p;
}

ExposureRequest Request(int w, int h, uint64_t frame = 0) {
  ExposureRequest r;
  r.exposure_s = 1.0;
  r.seed = 99;
  r.frame = frame;
  r.sensor_width_px = w;
  r.sensor_height_px = h;
  return r;
}

std::vector<double> ToDouble(const Frame& f) { return {f.dn.data.begin(), f.dn.data.end()}; }

// Standard error of a sample variance: √((μ₄ − σ⁴)/n); for a normal
// variable μ₄ = 3σ⁴, for Poisson μ₄ − σ⁴ = μ + 2μ².
double VarSeNormal(double var, int64_t n) { return var * std::sqrt(2.0 / static_cast<double>(n - 1)); }

TEST(DetectorNoise, ShotNoiseIsPoissonInMeanAndVariance) {
  DetectorParams p = Quiet();
  const DetectorModel det(p);
  for (double mu : {0.3, 7.5, 250.0}) {
    const Stats s = Moments(ToDouble(det.Expose(Image<float>(512, 512, static_cast<float>(mu)), Request(512, 512))));
    EXPECT_NEAR(s.mean, 100 + mu, 3 * std::sqrt(mu / s.n)) << mu;
    EXPECT_NEAR(s.var, mu, 3 * std::sqrt((mu + 2 * mu * mu) / s.n)) << mu;
  }
}

TEST(DetectorNoise, ReadNoiseIsGaussianWithQuantisation) {
  DetectorParams p = Quiet();
  p.read_noise_e = 3.0;
  p.gain_dn_per_e = 1.0;
  const DetectorModel det(p);
  const Stats s = Moments(ToDouble(det.ExposeDark(512, 512, Request(512, 512))));
  // Rounding adds 1/12 DN² (Sheppard) for σ >> 1 DN.
  const double var = 9.0 + 1.0 / 12.0;
  EXPECT_NEAR(s.mean, 100, 3 * std::sqrt(var / s.n));
  EXPECT_NEAR(s.var, var, 3 * VarSeNormal(var, s.n));
}

TEST(DetectorNoise, ResetNoiseIsKtcWithoutCdsAndGoneWithIt) {
  DetectorParams p = Quiet();
  p.correlated_double_sampling = false;
  p.sense_node_capacitance_f = 2.0e-15;
  p.temperature_c = 27.0;
  // σ = √(k T C)/q = √(1.380649e-23 · 300.15 · 2e-15)/1.602176634e-19 ≈ 18.0 e⁻.
  const double sigma_e = std::sqrt(1.380649e-23 * 300.15 * 2e-15) / 1.602176634e-19;
  EXPECT_NEAR(p.ResetNoiseE(27.0), sigma_e, 1e-12);
  const Stats s = Moments(ToDouble(DetectorModel(p).ExposeDark(512, 512, Request(512, 512))));
  const double var = sigma_e * sigma_e + 1.0 / 12.0;
  EXPECT_NEAR(s.var, var, 3 * VarSeNormal(var, s.n));
  p.correlated_double_sampling = true;
  const Stats cds = Moments(ToDouble(DetectorModel(p).ExposeDark(512, 512, Request(512, 512))));
  EXPECT_EQ(cds.var, 0.0);
}

TEST(DetectorNoise, DarkCurrentScalesWithExposureAndDoublesPerDoublingTemperature) {
  DetectorParams p = Quiet();
  p.dark_current_e_per_s = 20.0;
  p.dark_reference_c = 20.0;
  p.dark_doubling_c = 7.0;
  const DetectorModel det(p);
  for (auto [t_s, temp_c] : {std::pair{0.5, 20.0}, std::pair{2.0, 20.0}, std::pair{0.5, 34.0}}) {
    ExposureRequest r = Request(400, 400);
    r.exposure_s = t_s;
    r.temperature_c = temp_c;
    const double mu = 20.0 * t_s * std::exp2((temp_c - 20.0) / 7.0);
    const Stats s = Moments(ToDouble(det.ExposeDark(400, 400, r)));
    EXPECT_NEAR(s.mean - 100, mu, 3 * std::sqrt(mu / s.n)) << t_s << " s " << temp_c << " C";
    EXPECT_NEAR(s.var, mu, 3 * std::sqrt((mu + 2 * mu * mu) / s.n));  // Poisson: dark shot noise
    EXPECT_NEAR(det.DarkElectrons(t_s, temp_c), mu, 1e-9);
  }
}

TEST(DetectorFixedPattern, DsnuMapHasConfiguredMeanSpreadAndHotPixels) {
  DetectorParams p = Quiet();
  p.dark_current_e_per_s = 12.0;
  p.dsnu_e_per_s = 4.0;
  p.hot_pixel_fraction = 1e-3;
  p.hot_pixel_min_e_per_s = 500;
  p.hot_pixel_max_e_per_s = 5000;
  const DetectorModel det(p);
  const FixedPattern& fp = det.Pattern(1024, 1024);
  std::vector<double> normal;
  int64_t hot = 0;
  for (size_t i = 0; i < fp.dark_e_per_s.data.size(); ++i) {
    if (fp.hot[i]) {
      ++hot;
      EXPECT_GE(fp.dark_e_per_s.data[i], 500 * (1 - 1e-6));
      EXPECT_LE(fp.dark_e_per_s.data[i], 5000 * (1 + 1e-6));
    } else {
      normal.push_back(fp.dark_e_per_s.data[i]);
    }
  }
  const Stats s = Moments(normal);
  EXPECT_NEAR(s.mean, 12.0, 4 * std::sqrt(16.0 / s.n));
  // Log-normal with CV 1/3: kurtosis excess ≈ 3.7, so SE(var) ≈ σ² √((κ − 1)/n) with κ ≈ 6.7.
  EXPECT_NEAR(s.var, 16.0, 4 * 16.0 * std::sqrt(5.7 / static_cast<double>(s.n)));
  const double n = 1024.0 * 1024.0;
  EXPECT_NEAR(static_cast<double>(hot), 1e-3 * n, 4 * std::sqrt(1e-3 * n));
  EXPECT_NEAR(det.DarkElectrons(1.0), (1 - 1e-3) * 12.0 + 1e-3 * 4500 / std::log(10.0), 1e-9);
}

TEST(DetectorFixedPattern, PrnuMapHasMeanOneAndConfiguredSpreadAndShowsInFlats) {
  DetectorParams p = Quiet();
  p.prnu_fraction = 0.01;
  const DetectorModel det(p);
  const FixedPattern& fp = det.Pattern(512, 512);
  const Stats s = Moments(fp.prnu_gain.data);
  EXPECT_NEAR(s.mean, 1.0, 4 * 0.01 / std::sqrt(static_cast<double>(s.n)));
  EXPECT_NEAR(s.var, 1e-4, 4 * VarSeNormal(1e-4, s.n));
  // A flat of μ e⁻: pixel i has mean K_i μ. The 16-frame stack regressed
  // on the truth map (K_i − 1) μ has slope 1.
  const double mu = 4e4;
  std::vector<double> avg(512 * 512, 0.0);
  for (int k = 0; k < 16; ++k) {
    const Frame f = det.Expose(Image<float>(512, 512, static_cast<float>(mu)), Request(512, 512, k));
    for (size_t i = 0; i < avg.size(); ++i) avg[i] += (f.dn.data[i] - 100.0) / 16.0;
  }
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < avg.size(); ++i) {
    const double dx = (fp.prnu_gain.data[i] - 1.0) * mu, dy = avg[i] - mu;
    sxy += dx * dy, sxx += dx * dx;
  }
  // Regression slope of the stack on the truth map: 1 within its SE
  // √(σ_shot²/16 / Σdx²).
  EXPECT_NEAR(sxy / sxx, 1.0, 4 * std::sqrt(mu / 16.0 / sxx));
}

TEST(DetectorFixedPattern, ColumnFpnIsAFixedOffsetPerColumn) {
  DetectorParams p = Quiet();
  p.column_fpn_e = 2.0;
  p.read_noise_e = 1.0;
  const DetectorModel det(p);
  const int w = 2048, h = 256;
  const Frame f = det.ExposeDark(w, h, Request(w, h));
  const FixedPattern& fp = det.Pattern(w, h);
  const Stats cols = Moments(fp.column_offset_e);
  EXPECT_NEAR(cols.var, 4.0, 4 * VarSeNormal(4.0, cols.n));
  // Each column's mean over 256 rows recovers its offset within σ_read/√256 (+ rounding).
  const double se = std::sqrt((1.0 + 1.0 / 12.0) / h);
  double max_z = 0, chi2 = 0;
  for (int x = 0; x < w; ++x) {
    double m = 0;
    for (int y = 0; y < h; ++y) m += f.dn.at(x, y);
    const double z = (m / h - 100 - fp.column_offset_e[x]) / se;
    max_z = std::max(max_z, std::fabs(z));
    chi2 += z * z;
  }
  // Bonferroni over 2048 columns at 0.1%: 2048 · 2Φ(−z) = 1e-3 gives z = 5.03;
  // and Σz² ~ χ²(2048), whose 0.1% tails are 2048 ± 3.09·√(2·2048).
  EXPECT_LT(max_z, 5.03);
  EXPECT_NEAR(chi2, w, 3.09 * std::sqrt(2.0 * w));
}

// Mean over columns of each row minus the frame mean: the row offsets.
std::vector<double> RowMeans(const Frame& f) {
  std::vector<double> rows(f.height());
  for (int y = 0; y < f.height(); ++y) {
    double m = 0;
    for (int x = 0; x < f.width(); ++x) m += f.dn.at(x, y);
    rows[y] = m / f.width();
  }
  const double all = std::accumulate(rows.begin(), rows.end(), 0.0) / rows.size();
  for (double& r : rows) r -= all;
  return rows;
}

TEST(DetectorNoise, RowFlickerNoiseHasOneOverFSpectrumAndIsTemporal) {
  DetectorParams p = Quiet();
  p.row_noise_e = 3.0;
  p.read_noise_e = 0.5;
  const DetectorModel det(p);
  const int w = 256, h = 512, frames = 48;
  const std::vector<double> expected = FlickerPowerSpectrum(h, 1.0);
  // Periodogram of the row means, averaged over frames, in four octave
  // bands; a Gaussian periodogram bin is exponential (relative SD 1), so a
  // band mean of m bins × frames has relative SE 1/√(m·frames).
  const std::vector<std::pair<int, int>> bands = {{1, 4}, {4, 16}, {16, 64}, {64, 256}};
  std::vector<double> measured(bands.size(), 0.0);
  std::vector<double> first_rows;
  for (int k = 0; k < frames; ++k) {
    const std::vector<double> rows = RowMeans(det.ExposeDark(w, h, Request(w, h, k)));
    if (k == 0) first_rows = rows;
    if (k == 1) EXPECT_NE(rows, first_rows);  // temporal: a new realisation every frame
    for (size_t b = 0; b < bands.size(); ++b) {
      for (int j = bands[b].first; j < bands[b].second; ++j) {
        std::complex<double> c = 0;
        for (int y = 0; y < h; ++y) c += rows[y] * std::polar(1.0, -2 * M_PI * j * y / h);
        measured[b] += std::norm(c) / h;
      }
    }
  }
  for (size_t b = 0; b < bands.size(); ++b) {
    const int m = bands[b].second - bands[b].first;
    double expect = 0;
    for (int j = bands[b].first; j < bands[b].second; ++j) expect += 9.0 * expected[j];
    // White pixel noise leaking into the row means: (σ_read² + 1/12)/w per bin.
    expect += m * (0.25 + 1.0 / 12.0) / w;
    EXPECT_NEAR(measured[b] / frames / expect, 1.0, 4.0 / std::sqrt(m * frames)) << "band " << b;
  }
}

// Pearson correlation of two equally long series.
double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const Stats sa = Moments(a), sb = Moments(b);
  double c = 0;
  for (size_t i = 0; i < a.size(); ++i) c += (a[i] - sa.mean) * (b[i] - sb.mean);
  return c / static_cast<double>(a.size() - 1) / std::sqrt(sa.var * sb.var);
}

TEST(DetectorNoise, ShotAndReadNoiseAreWhiteInSpaceAndTime) {
  DetectorParams p = Quiet();
  p.read_noise_e = 4.0;
  const DetectorModel det(p);
  const int w = 512, h = 512;
  const Image<float> light(w, h, 50.0f);
  const std::vector<double> f0 = ToDouble(det.Expose(light, Request(w, h, 0)));
  const std::vector<double> f1 = ToDouble(det.Expose(light, Request(w, h, 1)));
  // Under independence a sample correlation of n pairs has SD 1/√n.
  const double se = 1.0 / std::sqrt(static_cast<double>(w * h));
  EXPECT_NEAR(Correlation(f0, f1), 0.0, 4 * se);  // frame to frame
  std::vector<double> left, right, up, down;
  for (int y = 0; y + 1 < h; y += 2) {
    for (int x = 0; x + 1 < w; x += 2) {
      left.push_back(f0[y * w + x]), right.push_back(f0[y * w + x + 1]);
      up.push_back(f0[y * w + x]), down.push_back(f0[(y + 1) * w + x]);
    }
  }
  const double se_pairs = 1.0 / std::sqrt(static_cast<double>(left.size()));
  EXPECT_NEAR(Correlation(left, right), 0.0, 4 * se_pairs);  // neighbours in a row
  EXPECT_NEAR(Correlation(up, down), 0.0, 4 * se_pairs);     // neighbours in a column
}

TEST(DetectorNoise, ColumnFlickerNoiseIsSharedByAColumnAndChangesEveryFrame) {
  DetectorParams p = Quiet();
  p.column_noise_e = 2.0;
  const DetectorModel det(p);
  const int w = 512, h = 256;
  auto column_means = [&](uint64_t frame) {
    const Frame f = det.ExposeDark(w, h, Request(w, h, frame));
    std::vector<double> cols(w, 0.0);
    for (int y = 0; y < h; ++y) for (int x = 0; x < w; ++x) cols[x] += f.dn.at(x, y) / static_cast<double>(h);
    return cols;
  };
  // Column offsets of rms 2 e⁻ (gain 1): the column means' spread is
  // σ_col² + (rounding 1/12)/h; the 1/f sequence has unit expected variance,
  // but one realisation of a correlated sequence scatters, so compare the
  // mean over 16 frames with a 4σ band from their spread.
  std::vector<double> vars, corr_next;
  std::vector<double> previous;
  for (int k = 0; k < 16; ++k) {
    const std::vector<double> cols = column_means(k);
    vars.push_back(Moments(cols).var);
    if (!previous.empty()) corr_next.push_back(Correlation(previous, cols));
    previous = cols;
  }
  const Stats v = Moments(vars);
  EXPECT_NEAR(v.mean, 4.0 + 1.0 / 12.0 / h, 4 * std::sqrt(v.var / 16));
  // A new realisation each frame: frame-to-frame correlations average 0
  // (their SE from their own spread; the sequences are correlated within).
  const Stats c = Moments(corr_next);
  EXPECT_NEAR(c.mean, 0.0, 4 * std::sqrt(c.var / static_cast<double>(c.n)));
}

TEST(DetectorNoise, FlickerSequenceHasUnitVarianceAndWhiteLimit) {
  // The values within a sequence are correlated, so the standard error of
  // the mean square comes from the spread of the per-sequence mean squares.
  const int n = 1000, reps = 200;
  std::vector<double> per_sequence;
  for (int k = 0; k < reps; ++k) {
    double s2 = 0;
    for (double v : FlickerSequence(n, 1.0, 3, Stream::kRowNoise, 0, k)) s2 += v * v;
    per_sequence.push_back(s2 / n);
  }
  const Stats s = Moments(per_sequence);
  EXPECT_NEAR(s.mean, 1.0, 4 * std::sqrt(s.var / reps));
  const std::vector<double> white = FlickerPowerSpectrum(64, 0.0);
  for (int j = 1; j < 64; ++j) EXPECT_NEAR(white[j], 64.0 / 63.0, 1e-12);
}

TEST(DetectorChain, NonlinearityAndFullWell) {
  DetectorParams p = Quiet();
  p.full_well_e = 1000;
  p.nonlinearity = 0.05;
  const DetectorModel det(p);
  const Frame sat = det.Expose(Image<float>(8, 8, 1e6f), Request(8, 8));
  for (uint16_t v : sat.dn.data) EXPECT_EQ(v, 100 + 950);  // FW (1 − β)
  // The metadata's saturation level sits just below it (Quiet: no noise).
  EXPECT_EQ(sat.meta.saturation_dn, 100 + 950);
  EXPECT_EQ(sat.SaturationDn(), 1050);
  const Stats half = Moments(ToDouble(det.Expose(Image<float>(256, 256, 500.0f), Request(256, 256))));
  // E[n − β n²/FW] = μ − β (μ + μ²)/FW at μ = 500: 500 − 0.05·250500/1000 = 487.475.
  EXPECT_NEAR(half.mean - 100, 500 - 0.05 * (500 + 500.0 * 500) / 1000, 3 * std::sqrt(500.0 / half.n));
}

TEST(FlatSources, RippleIsAPlaneWaveInSensorPixels) {
  FlatIllumination f{100.0, {1, 1, 1}, 0.2, -0.1, 0.3, {{0.05, 37.0, 0.4, 1.1}, {0.02, 91.0, 2.0, -0.3}}};
  ExposureRequest window = Request(64, 48);
  window.sensor_width_px = 200, window.sensor_height_px = 100, window.origin_x_px = 17, window.origin_y_px = 9;
  const Image<float> light = FlatLightElectrons(f, BayerPattern::kMono, 2.0, 64, 48, window);
  for (int y = 0; y < 48; y += 5) {
    for (int x = 0; x < 64; x += 3) {
      const double sx = x + 17.5, sy = y + 9.5, u = sx / 200 - 0.5, v = sy / 100 - 0.5;
      double shape = 1 + 0.2 * u - 0.1 * v + 0.3 * (u * u + v * v);
      for (const Ripple& w : f.ripples) {
        shape += w.amplitude * std::cos(2 * M_PI * (sx * std::cos(w.angle_rad) + sy * std::sin(w.angle_rad)) / w.period_px + w.phase_rad);
      }
      EXPECT_NEAR(light.at(x, y), 200.0 * shape, 2e-4) << x << "," << y;
    }
  }
}

TEST(DetectorChain, AdcClipsAndQuantisesAtItsBitDepth) {
  DetectorParams p = Quiet();
  p.adc_bits = 10;
  p.gain_dn_per_e = 2.0;
  const DetectorModel det(p);
  const Frame f = det.Expose(Image<float>(16, 16, 5000.0f), Request(16, 16));
  for (uint16_t v : f.dn.data) EXPECT_EQ(v, 1023);
  EXPECT_EQ(f.meta.adc_bits, 10);
  EXPECT_DOUBLE_EQ(f.meta.gain_dn_per_e, 2.0);
}

TEST(DetectorChain, AnalogGainMultipliesSignalAndPreAmpNoiseNotAdcNoise) {
  DetectorParams p = Quiet();
  p.read_noise_e = 2.0;
  p.adc_noise_dn = 1.5;
  p.analog_gain = 4.0;
  p.gain_dn_per_e = 0.5;
  const Stats s = Moments(ToDouble(DetectorModel(p).ExposeDark(512, 512, Request(512, 512))));
  const double var = std::pow(0.5 * 4.0 * 2.0, 2) + 1.5 * 1.5 + 1.0 / 12.0;
  EXPECT_NEAR(s.var, var, 3 * VarSeNormal(var, s.n));
}

TEST(DetectorChain, OpticalBlackBorderSeesDarkAndBiasButNoLight) {
  DetectorParams p = Quiet();
  p.dark_current_e_per_s = 30;
  p.optical_black = {4, 2, 3, 1};
  const DetectorModel det(p);
  const Frame f = det.Expose(Image<float>(64, 32, 5000.0f), Request(64, 32));
  std::vector<double> masked;
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 64; ++x) {
      const bool ob = x < 4 || x >= 62 || y < 3 || y >= 31;
      if (ob) masked.push_back(f.dn.at(x, y));
      else EXPECT_GT(f.dn.at(x, y), 4000);
    }
  }
  const Stats s = Moments(masked);
  EXPECT_NEAR(s.mean, 130, 4 * std::sqrt(30.0 / s.n));
  EXPECT_EQ(f.meta.extra.at("optical_black_px"), "4,2,3,1");
}

TEST(DetectorChain, BlackLevelDriftsWithTemperature) {
  DetectorParams p = Quiet();
  p.black_level_drift_dn_per_c = 0.5;
  ExposureRequest r = Request(8, 8);
  r.temperature_c = p.temperature_c + 10;
  const Frame f = DetectorModel(p).ExposeDark(8, 8, r);
  for (uint16_t v : f.dn.data) EXPECT_EQ(v, 105);
  EXPECT_DOUBLE_EQ(f.meta.black_level_dn, 105);
}

// Acceptance 3: fixed maps identical across runs, seeds, threads and windows;
// temporal noise differs between frames.
TEST(DetectorReproducibility, FixedPatternDependsOnlyOnTheSerial) {
  DetectorParams p;  // the defaults: every fixed pattern on
  const DetectorModel a(p), b(p);
  EXPECT_EQ(a.Pattern(300, 200).dark_e_per_s.data, b.Pattern(300, 200).dark_e_per_s.data);
  EXPECT_EQ(a.Pattern(300, 200).prnu_gain.data, b.Pattern(300, 200).prnu_gain.data);
  DetectorParams other = p;
  other.sensor_serial = 2;
  EXPECT_NE(DetectorModel(other).Pattern(300, 200).prnu_gain.data, a.Pattern(300, 200).prnu_gain.data);
  // Averaged dark frames of two seeds converge to the same map (DSNU is fixed).
  DetectorParams bright = p;
  bright.dark_current_e_per_s = 400;
  bright.dsnu_e_per_s = 100;
  bright.read_noise_e = 0;
  const DetectorModel det(bright);
  std::vector<double> mean_seed1(300 * 200, 0), mean_seed2(300 * 200, 0);
  for (int k = 0; k < 8; ++k) {
    ExposureRequest r1 = Request(300, 200, k), r2 = Request(300, 200, k);
    r2.seed = 12345;
    const Frame f1 = det.ExposeDark(300, 200, r1), f2 = det.ExposeDark(300, 200, r2);
    EXPECT_NE(f1.dn.data, f2.dn.data);
    for (size_t i = 0; i < mean_seed1.size(); ++i) mean_seed1[i] += f1.dn.data[i], mean_seed2[i] += f2.dn.data[i];
  }
  double sxy = 0, sxx = 0, syy = 0;
  const double m1 = std::accumulate(mean_seed1.begin(), mean_seed1.end(), 0.0) / mean_seed1.size();
  const double m2 = std::accumulate(mean_seed2.begin(), mean_seed2.end(), 0.0) / mean_seed2.size();
  for (size_t i = 0; i < mean_seed1.size(); ++i) {
    sxy += (mean_seed1[i] - m1) * (mean_seed2[i] - m2);
    sxx += (mean_seed1[i] - m1) * (mean_seed1[i] - m1);
    syy += (mean_seed2[i] - m2) * (mean_seed2[i] - m2);
  }
  // Map variance (0.618·100)² ≈ 3800 DN² vs shot variance of an 8-frame
  // mean 0.618²·400/8 ≈ 19 DN²: correlation ≈ 0.995.
  EXPECT_GT(sxy / std::sqrt(sxx * syy), 0.99);
}

TEST(DetectorReproducibility, FramesAreBitIdenticalOnAnyThreadCountAndInAnyWindow) {
  DetectorParams p;
  p.row_noise_e = 1.0;
  p.column_noise_e = 1.0;
  p.column_fpn_e = 1.0;
  p.correlated_double_sampling = false;
  p.optical_black = {8, 8, 8, 8};
  const DetectorModel det(p);
  const int w = 320, h = 240;
  Image<float> light(w, h);
  for (int i = 0; i < w * h; ++i) light.data[i] = static_cast<float>((i * 37) % 20000) * 0.01f;  // means 0–200
  ExposureRequest r = Request(w, h, 3);
  r.threads = 1;
  const Frame one = det.Expose(light, r);
  r.threads = 2;
  EXPECT_EQ(det.Expose(light, r).dn.data, one.dn.data);
  r.threads = 7;
  EXPECT_EQ(det.Expose(light, r).dn.data, one.dn.data);
  // A window of the same frame.
  const int x0 = 101, y0 = 57, ww = 63, wh = 41;
  Image<float> part(ww, wh);
  for (int y = 0; y < wh; ++y) for (int x = 0; x < ww; ++x) part.at(x, y) = light.at(x + x0, y + y0);
  ExposureRequest rw = r;
  rw.origin_x_px = x0;
  rw.origin_y_px = y0;
  const Frame win = det.Expose(part, rw);
  for (int y = 0; y < wh; ++y) {
    for (int x = 0; x < ww; ++x) ASSERT_EQ(win.dn.at(x, y), one.dn.at(x + x0, y + y0)) << x << "," << y;
  }
  ExposureRequest next = Request(w, h, 4);
  EXPECT_NE(det.Expose(light, next).dn.data, one.dn.data);
}

TEST(DetectorChain, ExpectedElectronsAreTheMeanOfTheFrames) {
  DetectorParams p = Quiet();
  p.prnu_fraction = 0.05;
  p.dark_current_e_per_s = 30;
  p.dsnu_e_per_s = 10;
  p.optical_black = {2, 0, 0, 0};
  const DetectorModel det(p);
  const Image<float> light(16, 8, 200.0f);
  const ExposureRequest r = Request(16, 8);
  const Image<float> mu = det.ExpectedElectrons(light, r);
  std::vector<double> sum(16 * 8, 0.0);
  const int frames = 400;
  for (int k = 0; k < frames; ++k) {
    const Frame f = det.Expose(light, Request(16, 8, k));
    for (int i = 0; i < 16 * 8; ++i) sum[i] += f.dn.data[i] - 100.0;
  }
  for (int i = 0; i < 16 * 8; ++i) {
    EXPECT_NEAR(sum[i] / frames, mu.data[i], 4 * std::sqrt((mu.data[i] + 1.0 / 12) / frames)) << i;
  }
  EXPECT_LT(mu.at(0, 0), 40.0f);   // optical black: dark only
  EXPECT_GT(mu.at(5, 5), 180.0f);
}

TEST(DetectorParamsValidation, RejectsImpossibleValuesNamingKeyAndRange) {
  auto message = [](DetectorParams p) {
    try {
      ValidateDetectorParams(p, "cam.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  DetectorParams p;
  p.read_noise_e = -1;
  EXPECT_EQ(message(p), "cam.yaml: detector.read_noise_e: out of range (got -1; accepted: [0, 10000])");
  p = {};
  p.gain_dn_per_e = 0;
  EXPECT_THAT(message(p), ::testing::HasSubstr("detector.gain_dn_per_e: out of range (got 0; accepted: (0, 1000])"));
  p = {};
  p.full_well_e = -5;
  EXPECT_THAT(message(p), ::testing::HasSubstr("detector.full_well_e"));
  p = {};
  p.adc_bits = 17;
  EXPECT_EQ(message(p), "cam.yaml: detector.adc_bits: out of range (got 17; accepted: integer in [1, 16])");
  p = {};
  p.temperature_c = 95;
  EXPECT_EQ(message(p), "cam.yaml: detector.temperature_c: out of range (got 95; accepted: [-30, 70])");
  p = {};
  p.dsnu_e_per_s = std::nan("");
  EXPECT_THAT(message(p), ::testing::HasSubstr("detector.dsnu_e_per_s: out of range (got nan"));
  p = {};
  p.black_level_dn = 5000;
  EXPECT_THAT(message(p), ::testing::HasSubstr("detector.black_level_dn: out of range (got 5000; accepted: [0, 4095])"));
  // An exposure outside the model's temperature range.
  const DetectorModel det(DetectorParams{});
  ExposureRequest r = Request(4, 4);
  r.temperature_c = -55;
  EXPECT_THROW(det.ExposeDark(4, 4, r), InputError);
}

}  // namespace
}  // namespace starsim::detector
