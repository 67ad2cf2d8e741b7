// Statistics of the counter-based generator against exact distributions.
#include "core/random.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace starsim {
namespace {

struct Moments {
  double mean = 0, var = 0;
};

template <typename Draw>
Moments Sample(int n, Draw draw) {
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = draw(i);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n;
  return {mean, (sum2 - n * mean * mean) / (n - 1)};
}

// Mean and variance within 3 standard errors: se(mean) = σ/√n and, for the
// variance, se(s²) = √((μ4 − σ⁴ (n−3)/(n−1)) / n).
void ExpectMoments(const Moments& m, double mean, double var, double mu4, int n) {
  EXPECT_NEAR(m.mean, mean, 3.0 * std::sqrt(var / n));
  EXPECT_NEAR(m.var, var, 3.0 * std::sqrt((mu4 - var * var * (n - 3.0) / (n - 1.0)) / n));
}

TEST(CounterRng, SameCounterSameNumbers) {
  CounterRng a(42, Stream::kShotNoise), b(42, Stream::kShotNoise);
  auto sa = a.At(0, 3, 12345), sb = b.At(0, 3, 12345);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(sa.Bits(), sb.Bits());
  auto other = CounterRng(42, Stream::kReadNoise).At(0, 3, 12345);
  EXPECT_NE(CounterRng(42, Stream::kShotNoise).At(0, 3, 12345).Bits(), other.Bits());
}

TEST(CounterRng, UniformMoments) {
  const CounterRng rng(7, Stream::kShotNoise);
  const int n = 400000;
  const Moments m = Sample(n, [&](int i) { return rng.At(0, 0, static_cast<uint64_t>(i)).Uniform(); });
  ExpectMoments(m, 0.5, 1.0 / 12.0, 1.0 / 80.0, n);
}

TEST(CounterRng, NormalMoments) {
  const CounterRng rng(7, Stream::kReadNoise);
  const int n = 400000;
  const Moments m = Sample(n, [&](int i) { return rng.At(0, 0, static_cast<uint64_t>(i)).Normal(); });
  ExpectMoments(m, 0.0, 1.0, 3.0, n);
}

class PoissonTest : public ::testing::TestWithParam<double> {};

TEST_P(PoissonTest, MomentsMatchPoisson) {
  const double lambda = GetParam();
  const CounterRng rng(11, Stream::kShotNoise);
  const int n = 300000;
  const Moments m = Sample(n, [&](int i) {
    return static_cast<double>(rng.At(0, 1, static_cast<uint64_t>(i)).Poisson(lambda));
  });
  // Poisson: mean = var = λ, fourth central moment λ(1 + 3λ).
  ExpectMoments(m, lambda, lambda, lambda * (1.0 + 3.0 * lambda), n);
}

TEST_P(PoissonTest, PmfChiSquare) {
  const double lambda = GetParam();
  const CounterRng rng(13, Stream::kShotNoise);
  const int n = 200000;
  const int kmax = static_cast<int>(lambda + 8.0 * std::sqrt(lambda) + 10.0);
  std::vector<double> counts(kmax + 1, 0.0);
  for (int i = 0; i < n; ++i) {
    const int64_t k = rng.At(0, 2, static_cast<uint64_t>(i)).Poisson(lambda);
    counts[std::min<int64_t>(k, kmax)] += 1.0;
  }
  // Pool bins with expected count < 20; chi² against the exact pmf.
  double chi2 = 0.0, expected_bin = 0.0, observed_bin = 0.0;
  int dof = -1;
  for (int k = 0; k <= kmax; ++k) {
    const double pk = std::exp(k * std::log(lambda) - lambda - std::lgamma(k + 1.0));
    expected_bin += n * pk;
    observed_bin += counts[k];
    if (expected_bin >= 20.0 || k == kmax) {
      chi2 += (observed_bin - expected_bin) * (observed_bin - expected_bin) / expected_bin;
      ++dof;
      expected_bin = observed_bin = 0.0;
    }
  }
  // chi² ≈ dof ± √(2 dof); 5σ keeps the false-alarm rate below 1e-6.
  EXPECT_LT(chi2, dof + 5.0 * std::sqrt(2.0 * dof)) << "dof " << dof;
}

INSTANTIATE_TEST_SUITE_P(Means, PoissonTest, ::testing::Values(0.3, 2.0, 9.5, 10.0, 37.0, 1000.0));

}  // namespace
}  // namespace starsim
