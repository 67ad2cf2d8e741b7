#include "core/batch_random.h"

#include <cmath>

#include "core/errors.h"

namespace starsim {

namespace {

constexpr uint32_t kPhiloxM0 = 0xD2511F53u, kPhiloxM1 = 0xCD9E8D57u;
constexpr uint32_t kPhiloxW0 = 0x9E3779B9u, kPhiloxW1 = 0xBB67AE85u;

}  // namespace

// Integer arithmetic only, so every clone gives the same words.
#ifndef STARSIM_NO_TARGET_CLONES
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void Philox4x32Rows(uint64_t seed, uint32_t stream, uint64_t trial, uint64_t frame, uint64_t first_pixel,
                    size_t n, PhiloxWords* out) {
  STARSIM_CHECK(trial < (uint64_t{1} << 32) && frame < (uint64_t{1} << 32));
  STARSIM_CHECK(first_pixel + n <= (uint64_t{1} << 32));
  out->Resize(n);
  uint32_t* __restrict c0 = out->w0.data();
  uint32_t* __restrict c1 = out->w1.data();
  uint32_t* __restrict c2 = out->w2.data();
  uint32_t* __restrict c3 = out->w3.data();
  for (size_t i = 0; i < n; ++i) {
    c0[i] = static_cast<uint32_t>(first_pixel + i);
    c1[i] = static_cast<uint32_t>(frame);
    c2[i] = static_cast<uint32_t>(trial);
    c3[i] = stream;
  }
  uint32_t k0 = static_cast<uint32_t>(seed), k1 = static_cast<uint32_t>(seed >> 32);
  // Ten rounds, the key bumped between them (Random123 philox4x32_R).
  for (int round = 0; round < 10; ++round) {
    if (round > 0) k0 += kPhiloxW0, k1 += kPhiloxW1;
    for (size_t i = 0; i < n; ++i) {
      const uint64_t p0 = static_cast<uint64_t>(kPhiloxM0) * c0[i];
      const uint64_t p1 = static_cast<uint64_t>(kPhiloxM1) * c2[i];
      const uint32_t hi0 = static_cast<uint32_t>(p0 >> 32), lo0 = static_cast<uint32_t>(p0);
      const uint32_t hi1 = static_cast<uint32_t>(p1 >> 32), lo1 = static_cast<uint32_t>(p1);
      const uint32_t x1 = c1[i], x3 = c3[i];
      c0[i] = hi1 ^ x1 ^ k0;
      c1[i] = lo1;
      c2[i] = hi0 ^ x3 ^ k1;
      c3[i] = lo0;
    }
  }
}

const PoissonTables& PoissonTables::Get() {
  static const PoissonTables tables;
  return tables;
}

PoissonTables::PoissonTables() : cdf_(static_cast<size_t>(kMaxTableMean) * kCdfLength),
                                 guide_(static_cast<size_t>(kMaxTableMean) * kGuideSize) {
  const double scale = 0x1.0p32;
  for (int level = 0; level < kMaxTableMean; ++level) {
    uint64_t* cdf = cdf_.data() + static_cast<size_t>(level) * kCdfLength;
    // pmf by the log-space recurrence, summed in long double.
    long double sum = 0.0L;
    for (int k = 0; k < kCdfLength - 1; ++k) {
      const long double log_p = level == 0 ? (k == 0 ? 0.0L : -INFINITY)
                                           : -static_cast<long double>(level) + k * std::log(static_cast<long double>(level)) -
                                                 std::lgamma(static_cast<long double>(k) + 1.0L);
      sum += std::exp(log_p);
      const long double t = std::floor(std::min(sum, 1.0L) * scale);
      cdf[k] = static_cast<uint64_t>(t);
    }
    cdf[kCdfLength - 1] = uint64_t{1} << 32;  // sentinel: every word is below it
    uint8_t* guide = guide_.data() + static_cast<size_t>(level) * kGuideSize;
    int k = 0;
    for (int j = 0; j < kGuideSize; ++j) {
      const uint64_t word = static_cast<uint64_t>(j) << (32 - kGuideBits);
      while (word >= cdf[k]) ++k;
      guide[j] = static_cast<uint8_t>(k);
    }
  }
}

const ZigguratNormal& ZigguratNormal::Get() {
  static const ZigguratNormal z;
  return z;
}

namespace {
constexpr double kZigR = 3.442619855899;           // right edge of the outermost layer
constexpr double kZigV = 9.91256303526217e-3;      // area of each layer
constexpr double kMagnitudeScale = 0x1.0p24;       // 24-bit magnitudes
}  // namespace

ZigguratNormal::ZigguratNormal() {
  // Marsaglia & Tsang (2000), J. Stat. Softw. 5(8), table set-up, with
  // layer 127 the outermost rectangle and layer 0 the base strip + tail.
  double dn = kZigR, tn = dn;
  const double q = kZigV / std::exp(-0.5 * dn * dn);
  k_[0] = static_cast<uint32_t>((dn / q) * kMagnitudeScale);
  k_[1] = 0;
  w_[0] = q / kMagnitudeScale;
  w_[127] = dn / kMagnitudeScale;
  f_[0] = 1.0;
  f_[127] = std::exp(-0.5 * dn * dn);
  for (int i = 126; i >= 1; --i) {
    dn = std::sqrt(-2.0 * std::log(kZigV / dn + std::exp(-0.5 * dn * dn)));
    k_[i + 1] = static_cast<uint32_t>((dn / tn) * kMagnitudeScale);
    tn = dn;
    f_[i] = std::exp(-0.5 * dn * dn);
    w_[i] = dn / kMagnitudeScale;
  }
}

double ZigguratNormal::Slow(uint32_t word, LazyDrawSequence& lazy) const {
  DrawSequence& fallback = lazy.Get();
  for (;;) {
    const int layer = static_cast<int>(word & 127u);
    const uint32_t magnitude = word >> 8;
    const bool negative = (word & 128u) != 0;
    const double x = magnitude * w_[layer];
    if (magnitude < k_[layer]) return negative ? -x : x;
    if (layer == 0) {
      // The tail beyond R (Marsaglia 1964).
      double xt, yt;
      do {
        xt = -std::log(fallback.Uniform()) / kZigR;
        yt = -std::log(fallback.Uniform());
      } while (yt + yt < xt * xt);
      return negative ? -(kZigR + xt) : kZigR + xt;
    }
    if (f_[layer] + fallback.Uniform() * (f_[layer - 1] - f_[layer]) < std::exp(-0.5 * x * x)) {
      return negative ? -x : x;
    }
    word = static_cast<uint32_t>(fallback.Bits());
  }
}

}  // namespace starsim
