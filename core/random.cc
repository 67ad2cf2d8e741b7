#include "core/random.h"

#include <cmath>

namespace starsim {

uint64_t DrawSequence::Bits() {
  if (used_ == 4) {
    block_ = Philox()(counter_, key_);
    counter_.v[3] += 1;
    used_ = 0;
  }
  return block_.v[used_++];
}

double DrawSequence::Uniform() {
  // (k + 0.5) / 2^53 for k in [0, 2^53): never 0, never 1.
  return (static_cast<double>(Bits() >> 11) + 0.5) * 0x1.0p-53;
}

double DrawSequence::Normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  const double radius = std::sqrt(-2.0 * std::log(Uniform()));
  const double angle = 2.0 * M_PI * Uniform();
  spare_normal_ = radius * std::sin(angle);
  has_spare_normal_ = true;
  return radius * std::cos(angle);
}

int64_t DrawSequence::Poisson(double mean) {
  if (!(mean > 0.0)) return 0;
  return mean < 10.0 ? PoissonInversion(mean) : PoissonPtrs(mean);
}

int64_t DrawSequence::PoissonInversion(double mean) {
  const double u = Uniform();
  double p = std::exp(-mean);
  double cdf = p;
  int64_t k = 0;
  // The tail beyond k = 200 has probability < 1e-200 for mean < 10.
  while (u > cdf && k < 200) {
    ++k;
    p *= mean / static_cast<double>(k);
    cdf += p;
  }
  return k;
}

int64_t DrawSequence::PoissonPtrs(double mean) {
  // Hörmann (1993), algorithm PTRS, constants from his Table 1.
  const double sqrt_mean = std::sqrt(mean);
  const double log_mean = std::log(mean);
  const double b = 0.931 + 2.53 * sqrt_mean;
  const double a = -0.059 + 0.02483 * b;
  const double inv_alpha = 1.1239 + 1.1328 / (b - 3.4);
  const double v_r = 0.9277 - 3.6224 / (b - 2.0);
  for (;;) {
    const double u = Uniform() - 0.5;
    const double v = Uniform();
    const double us = 0.5 - std::fabs(u);
    const double k = std::floor((2.0 * a / us + b) * u + mean + 0.43);
    if (us >= 0.07 && v <= v_r) return static_cast<int64_t>(k);
    if (k < 0.0 || (us < 0.013 && v > us)) continue;
    const double lhs = std::log(v) + std::log(inv_alpha) - std::log(a / (us * us) + b);
    const double rhs = -mean + k * log_mean - std::lgamma(k + 1.0);
    if (lhs <= rhs) return static_cast<int64_t>(k);
  }
}

CounterRng::CounterRng(uint64_t seed, uint64_t stream) {
  key_ = {{seed, stream}};
}

DrawSequence CounterRng::At(uint64_t trial, uint64_t frame, uint64_t pixel) const {
  return DrawSequence(key_, {{trial, frame, pixel, 0}});
}

}  // namespace starsim
