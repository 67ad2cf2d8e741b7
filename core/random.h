// Counter-based random numbers (core/random.h).
//
// Every random draw in starsim is a pure function of
//   key     = (scenario seed, stream id)
//   counter = (trial, frame, pixel, draw block)
// through Random123's Philox4x64-10 (Salmon et al. 2011, SC'11). Nothing holds
// hidden state between pixels, so a frame is bit-identical on any number of
// threads, in any tiling and when only a window of it is rendered: pixel p of
// frame f always sees the same numbers. See docs/conventions.md.
//
// Example:
//   CounterRng rng(seed, Stream::kShotNoise);
//   auto draws = rng.At(/*trial=*/0, /*frame=*/f, /*pixel=*/y * width + x);
//   int64_t e = draws.Poisson(mean_e);
//   double read_e = sigma_e * draws.Normal();
#pragma once

#include <cstdint>

#include <Random123/philox.h>

namespace starsim {

// Named stream ids: independent sequences under one scenario seed.
enum class Stream : uint64_t {
  kShotNoise = 1,
  kReadNoise = 2,
  kDarkCurrent = 3,
  kRowNoise = 4,       // temporal 1/f row offsets
  kColumnNoise = 5,    // temporal 1/f column offsets
  kPixelNoise = 6,     // the detector's per-pixel words (core/batch_random.h)
  kSensorFixedPattern = 16,  // keyed by the sensor serial, not the frame seed
  kScenarioSampling = 32,
  kCalibrationCard = 33,   // card positions of the simulated detector calibration
  kStudySweep = 34,        // a study's random sweep values, counter (trial, axis, 0)
  kDatasetRobustness = 35, // a dataset's false, missing and dimmed stars, counter (frame, kind, 0)
};

// A sequence of draws for one counter prefix (trial, frame, pixel). Each
// Philox call yields four 64-bit words; the fourth counter word numbers the
// calls, so a sequence has 2^64 blocks.
class DrawSequence {
 public:
  using Philox = r123::Philox4x64;

  DrawSequence(Philox::key_type key, Philox::ctr_type counter) : key_(key), counter_(counter) {}

  // Uniform 64-bit word.
  uint64_t Bits();
  // Uniform double in the open interval (0, 1), 53 random bits.
  double Uniform();
  // Standard normal deviate (Box–Muller on two uniforms; both outputs used).
  double Normal();
  // Exact Poisson deviate with the given mean (>= 0): inversion by sequential
  // search below mean 10, transformed rejection PTRS (Hörmann 1993, Insurance:
  // Math. Econ. 12:39) above.
  int64_t Poisson(double mean);

 private:
  int64_t PoissonInversion(double mean);
  int64_t PoissonPtrs(double mean);

  Philox::key_type key_;
  Philox::ctr_type counter_;
  Philox::ctr_type block_{};
  int used_ = 4;  // words of block_ consumed
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

// The generator for one (seed, stream) key.
class CounterRng {
 public:
  CounterRng(uint64_t seed, Stream stream) : CounterRng(seed, static_cast<uint64_t>(stream)) {}
  CounterRng(uint64_t seed, uint64_t stream);

  DrawSequence At(uint64_t trial, uint64_t frame, uint64_t pixel) const;

 private:
  DrawSequence::Philox::key_type key_;
};

}  // namespace starsim
