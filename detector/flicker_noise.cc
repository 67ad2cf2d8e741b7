#include "detector/flicker_noise.h"

#include <cmath>
#include <complex>
#include <mutex>

#include <fftw3.h>

#include "core/errors.h"

namespace starsim::detector {

std::vector<double> FlickerPowerSpectrum(int n, double alpha) {
  STARSIM_CHECK(n >= 1);
  std::vector<double> power(n, 0.0);
  double sum = 0.0;
  for (int j = 1; j < n; ++j) {
    const int folded = std::min(j, n - j);  // frequency |f| of bin j, in cycles per n samples
    power[j] = std::pow(static_cast<double>(folded), -alpha);
    sum += power[j];
  }
  if (sum > 0) {
    for (double& p : power) p *= static_cast<double>(n) / sum;
  }
  return power;
}

std::vector<double> FlickerSequence(int n, double alpha, uint64_t seed, Stream stream, uint64_t trial,
                                    uint64_t frame) {
  STARSIM_CHECK(n >= 1);
  std::vector<double> x(n);
  const CounterRng rng(seed, stream);
  for (int k = 0; k < n; ++k) x[k] = rng.At(trial, frame, static_cast<uint64_t>(k)).Normal();
  if (n == 1) return {0.0};
  const std::vector<double> power = FlickerPowerSpectrum(n, alpha);
  std::vector<std::complex<double>> spectrum(n / 2 + 1);
  {
    // FFTW's planner is not thread-safe; execution is.
    static std::mutex planner;
    std::lock_guard<std::mutex> lock(planner);
    fftw_plan forward = fftw_plan_dft_r2c_1d(n, x.data(), reinterpret_cast<fftw_complex*>(spectrum.data()),
                                             FFTW_ESTIMATE);
    fftw_execute(forward);
    fftw_destroy_plan(forward);
    for (int j = 0; j <= n / 2; ++j) spectrum[j] *= std::sqrt(power[j]);
    fftw_plan inverse = fftw_plan_dft_c2r_1d(n, reinterpret_cast<fftw_complex*>(spectrum.data()), x.data(),
                                             FFTW_ESTIMATE);
    fftw_execute(inverse);
    fftw_destroy_plan(inverse);
  }
  for (double& v : x) v /= static_cast<double>(n);
  return x;
}

}  // namespace starsim::detector
