// Random numbers for whole rows of pixels at once (core/batch_random.h).
//
// The detector draws shot, dark and read noise for every pixel of every
// frame, so its generators must be both exact and fast. This file has the
// three pieces, each a pure function of its counter so that frames stay
// bit-identical on any number of threads and in any window:
//
//  * Philox4x32Rows — Random123's Philox4x32-10 (Salmon et al. 2011) for a
//    run of consecutive pixel counters, written so that the compiler
//    vectorises it (structure of arrays, 32×32→64-bit products). Counter =
//    (pixel, frame, trial, stream), key = the 64-bit seed; bit-identical
//    to r123::Philox4x32 (tested).
//  * PoissonTables — exact Poisson deviates for means below kMaxTableMean
//    from two 32-bit words: Poisson(μ) = Poisson(⌊μ⌋) + Poisson(μ − ⌊μ⌋)
//    (a sum of independent Poisson variables is Poisson). The integer part
//    is inverted through a precomputed CDF with a guide table (Chen & Asau
//    1974), the fractional part (< 1) by sequential inversion. Exact up to
//    the 2^-32 resolution of the words; larger means use DrawSequence.
//  * ZigguratNormal — Marsaglia & Tsang's (2000) 128-layer ziggurat with
//    independent bits for layer, sign and magnitude (Doornik 2005); the
//    rare wedge and tail cases (~1.2%) take their extra uniforms from a
//    per-pixel DrawSequence.
#pragma once

#include <array>
#include <cstdint>
#include <new>
#include <type_traits>
#include <vector>

#include "core/random.h"

namespace starsim {

// A pixel's DrawSequence, made only when a rare case needs it (the
// fallback of PoissonFromWords and ZigguratNormal): most pixels never do.
class LazyDrawSequence {
 public:
  LazyDrawSequence(const CounterRng& rng, uint64_t trial, uint64_t frame, uint64_t pixel)
      : rng_(rng), trial_(trial), frame_(frame), pixel_(pixel) {}
  DrawSequence& Get() {
    if (!made_) {
      new (storage_) DrawSequence(rng_.At(trial_, frame_, pixel_));
      made_ = true;
    }
    return *std::launder(reinterpret_cast<DrawSequence*>(storage_));
  }

 private:
  static_assert(std::is_trivially_destructible_v<DrawSequence>);
  const CounterRng& rng_;
  uint64_t trial_, frame_, pixel_;
  bool made_ = false;
  alignas(DrawSequence) unsigned char storage_[sizeof(DrawSequence)];  // uninitialised until Get()
};

// Four 32-bit words per pixel for pixels first_pixel .. first_pixel + n − 1.
struct PhiloxWords {
  std::vector<uint32_t> w0, w1, w2, w3;
  void Resize(size_t n) { w0.resize(n), w1.resize(n), w2.resize(n), w3.resize(n); }
};

void Philox4x32Rows(uint64_t seed, uint32_t stream, uint64_t trial, uint64_t frame, uint64_t first_pixel,
                    size_t n, PhiloxWords* out);

// exp(−r) for r in [0, 1], to 2e-15 relative (a few ulp), by a polynomial that the
// compiler vectorises (no libm call, same result on every machine).
inline double ExpNegUnit(double r) {
  // exp(−r) = exp(−r/8)^8; Taylor to degree 10 at |r/8| <= 1/8 leaves
  // (1/8)^11/11! ≈ 2.9e-18; the three squarings multiply the rounding error by 8.
  const double x = -0.125 * r;
  double p = 1.0 / 3628800.0;
  p = p * x + 1.0 / 362880.0;
  p = p * x + 1.0 / 40320.0;
  p = p * x + 1.0 / 5040.0;
  p = p * x + 1.0 / 720.0;
  p = p * x + 1.0 / 120.0;
  p = p * x + 1.0 / 24.0;
  p = p * x + 1.0 / 6.0;
  p = p * x + 0.5;
  p = p * x + 1.0;
  p = p * x + 1.0;
  p *= p;
  p *= p;
  return p * p;
}

class PoissonTables {
 public:
  static constexpr int kMaxTableMean = 64;  // means in [0, 64) use the tables
  static const PoissonTables& Get();

  // Poisson(mean) for 0 <= mean < kMaxTableMean from two uniform words;
  // exp_neg_frac = ExpNegUnit(mean − ⌊mean⌋).
  int Sample(double mean, double exp_neg_frac, uint32_t word_int, uint32_t word_frac) const {
    const int level = static_cast<int>(mean);
    return SampleLevel(level, word_int) + SampleFraction(mean - level, exp_neg_frac, word_frac);
  }

  // Poisson(level) for an integer level in [0, kMaxTableMean) from one word.
  int SampleLevel(int level, uint32_t word) const {
    const uint64_t* cdf = cdf_.data() + static_cast<size_t>(level) * kCdfLength;
    // The guide cell almost always holds no CDF step: one compare, rarely a loop.
    int k = guide_[static_cast<size_t>(level) * kGuideSize + (word >> (32 - kGuideBits))];
    k += word >= cdf[k];
    while (word >= cdf[k]) ++k;
    return k;
  }

  // Poisson(f) for a mean f below 1 by inversion: the first five CDF steps
  // branch-free, the rest (probability < 0.004) by the sequential search.
  static int SampleFraction(double f, double exp_neg_f, uint32_t word) {
    if (f <= 0.0) return 0;
    const double u = (static_cast<double>(word) + 0.5) * 0x1.0p-32;
    const double p1 = exp_neg_f * f, p2 = p1 * f * 0.5, p3 = p2 * f * (1.0 / 3.0), p4 = p3 * f * 0.25;
    const double c0 = exp_neg_f, c1 = c0 + p1, c2 = c1 + p2, c3 = c2 + p3, c4 = c3 + p4;
    if (u <= c4) return (u > c0) + (u > c1) + (u > c2) + (u > c3);
    double p = p4, cdf = c4;
    int k = 4;
    // P(k >= 20) < 1e-18 for f < 1, far below the word's resolution.
    while (u > cdf && k < 20) {
      ++k;
      p *= f / k;
      cdf += p;
    }
    return k;
  }

 private:
  static constexpr int kGuideBits = 12;
  static constexpr int kGuideSize = 1 << kGuideBits;
  static constexpr int kCdfLength = 192;  // CDF(k) reaches 1 − 2^-33 by k < 192 for μ < 64
  PoissonTables();
  std::vector<uint64_t> cdf_;   // ⌊2^32 · CDF_μ(k)⌋, last entry 2^32 (a sentinel)
  std::vector<uint8_t> guide_;  // smallest k with cdf[k] > j · 2^20: a lower bound for any word of cell j
};

// Exact Poisson(mean) for any mean >= 0: the tables below kMaxTableMean
// (two words), DrawSequence::Poisson (PTRS) above.
inline int64_t PoissonFromWords(double mean, double exp_neg_frac, uint32_t word_int, uint32_t word_frac,
                                LazyDrawSequence& fallback) {
  if (mean < PoissonTables::kMaxTableMean) {
    return PoissonTables::Get().Sample(mean, exp_neg_frac, word_int, word_frac);
  }
  return fallback.Get().Poisson(mean);
}

class ZigguratNormal {
 public:
  static const ZigguratNormal& Get();

  // A standard normal deviate from one word; `fallback` supplies the extra
  // uniforms the wedge and tail cases need.
  double Sample(uint32_t word, LazyDrawSequence& fallback) const {
    const int layer = static_cast<int>(word & 127u);
    const uint32_t magnitude = word >> 8;  // 24 bits
    if (magnitude < k_[layer]) {
      // Branch-free sign: a random sign is a 50% misprediction as a branch.
      const double sign = 1.0 - 2.0 * static_cast<double>((word >> 7) & 1u);
      return sign * (magnitude * w_[layer]);
    }
    return Slow(word, fallback);
  }

 private:
  ZigguratNormal();
  double Slow(uint32_t word, LazyDrawSequence& lazy) const;

  std::array<uint32_t, 128> k_{};  // quick-accept thresholds on the 24-bit magnitude
  std::array<double, 128> w_{};    // magnitude → x scale per layer
  std::array<double, 128> f_{};    // density exp(−x²/2) at the layer edges
};

}  // namespace starsim
