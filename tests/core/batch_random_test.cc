// The detector's batch generators against their definitions and exact
// distributions. Seeds are fixed, so each test is deterministic; the
// chi-square thresholds are the 0.1% quantiles, so a correct sampler would
// fail one of them with probability 1e-3 at a random seed.
#include "core/batch_random.h"

#include <cmath>
#include <map>

#include <Random123/philox.h>
#include <gtest/gtest.h>

namespace starsim {
namespace {

// Wilson–Hilferty approximation to the upper 0.1% point of χ²(ν).
double ChiSquareCritical(int dof) {
  const double z = 3.0902, v = dof;
  return v * std::pow(1.0 - 2.0 / (9.0 * v) + z * std::sqrt(2.0 / (9.0 * v)), 3);
}

// Pearson χ² of counts against the exact Poisson pmf, with cells pooled so
// that each expects >= 5, and its degrees of freedom (cells − 1).
std::pair<double, int> PoissonChiSquare(const std::map<int64_t, int64_t>& counts, double mean, int64_t n) {
  const double nd = static_cast<double>(n);
  double chi2 = 0, cell_e = 0, cell_o = 0, closed_e = 0, closed_o = 0;
  int cells = 0;
  for (int64_t k = 0;; ++k) {
    const double pk = std::exp(-mean + static_cast<double>(k) * std::log(mean) - std::lgamma(k + 1.0));
    cell_e += nd * pk;
    const auto it = counts.find(k);
    cell_o += it == counts.end() ? 0.0 : static_cast<double>(it->second);
    const double rest_e = nd - closed_e - cell_e;
    if (cell_e >= 5 && rest_e >= 5) {
      chi2 += (cell_o - cell_e) * (cell_o - cell_e) / cell_e;
      closed_e += cell_e, closed_o += cell_o, cell_e = cell_o = 0, ++cells;
    } else if (cell_e >= 5 || k > mean + 40 * std::sqrt(mean) + 40) {
      break;  // the remaining tail expects < 5: it joins the last cell
    }
  }
  const double last_e = nd - closed_e, last_o = nd - closed_o;
  chi2 += (last_o - last_e) * (last_o - last_e) / last_e;
  return {chi2, cells};  // cells + 1 cells, one constraint
}

TEST(Philox4x32Rows, MatchesRandom123BitForBit) {
  PhiloxWords words;
  const uint64_t seed = 0x0123456789abcdefULL;
  Philox4x32Rows(seed, 6, 3, 77, 1000, 37, &words);
  r123::Philox4x32 philox;
  const r123::Philox4x32::key_type key = {{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32)}};
  for (uint32_t i = 0; i < 37; ++i) {
    const r123::Philox4x32::ctr_type ctr = {{1000 + i, 77, 3, 6}};
    const auto out = philox(ctr, key);
    ASSERT_EQ(words.w0[i], out.v[0]);
    ASSERT_EQ(words.w1[i], out.v[1]);
    ASSERT_EQ(words.w2[i], out.v[2]);
    ASSERT_EQ(words.w3[i], out.v[3]);
  }
}

TEST(ExpNegUnit, AgreesWithLibmToAFewUlp) {
  for (int i = 0; i <= 1000; ++i) {
    const double r = i / 1000.0;
    EXPECT_NEAR(ExpNegUnit(r), std::exp(-r), 2e-15 * std::exp(-r)) << r;
  }
}

// Draws n Poisson deviates the way the detector does (words from a batch,
// fallback sequence per pixel).
std::map<int64_t, int64_t> DrawPoisson(double mean, int64_t n, double* sample_mean, double* sample_var) {
  std::map<int64_t, int64_t> counts;
  PhiloxWords words;
  const CounterRng fallback_rng(5, Stream::kShotNoise);
  const double exp_neg = ExpNegUnit(mean - std::floor(mean));
  double s = 0, s2 = 0;
  const int64_t batch = 4096;
  for (int64_t first = 0; first < n; first += batch) {
    Philox4x32Rows(5, 6, 0, 0, static_cast<uint64_t>(first), batch, &words);
    for (int64_t i = 0; i < batch && first + i < n; ++i) {
      LazyDrawSequence fb(fallback_rng, 0, 0, static_cast<uint64_t>(first + i));
      const int64_t k = PoissonFromWords(mean, exp_neg, words.w0[i], words.w1[i], fb);
      ++counts[k];
      s += static_cast<double>(k);
      s2 += static_cast<double>(k) * static_cast<double>(k);
    }
  }
  *sample_mean = s / n;
  *sample_var = (s2 - n * *sample_mean * *sample_mean) / (n - 1);
  return counts;
}

class PoissonExact : public ::testing::TestWithParam<double> {};

TEST_P(PoissonExact, ChiSquareMeanAndVariance) {
  const double mean = GetParam();
  const int64_t n = 1 << 20;
  double m, v;
  const auto counts = DrawPoisson(mean, n, &m, &v);
  // Standard errors: of the mean √(μ/n); of the variance √((μ₄ − σ⁴)/n)
  // with μ₄ = μ(1 + 3μ) for a Poisson variable.
  EXPECT_NEAR(m, mean, 3 * std::sqrt(mean / n));
  EXPECT_NEAR(v, mean, 3 * std::sqrt((mean * (1 + 3 * mean) - mean * mean) / n));
  const auto [chi2, dof] = PoissonChiSquare(counts, mean, n);
  EXPECT_LT(chi2, ChiSquareCritical(dof)) << "dof " << dof;
}

// The acceptance means, plus the table edges (integer, fractional, the
// last table level) and the first PTRS mean.
INSTANTIATE_TEST_SUITE_P(Means, PoissonExact,
                         ::testing::Values(0.1, 1.0, 10.0, 100.0, 1e4, 0.999, 2.5, 37.25, 63.9, 64.0));

TEST(ZigguratNormal, MomentsAndChiSquareAgainstTheNormalCdf) {
  const ZigguratNormal& zig = ZigguratNormal::Get();
  PhiloxWords words;
  const CounterRng fallback_rng(9, Stream::kReadNoise);
  const int64_t n = 1 << 21;
  const int bins = 64;  // equal-probability bins over the whole line
  std::vector<int64_t> counts(bins, 0);
  double s = 0, s2 = 0, s3 = 0, s4 = 0;
  for (int64_t first = 0; first < n; first += 4096) {
    Philox4x32Rows(9, 2, 0, 0, static_cast<uint64_t>(first), 4096, &words);
    for (int i = 0; i < 4096; ++i) {
      LazyDrawSequence fb(fallback_rng, 0, 0, static_cast<uint64_t>(first + i));
      const double z = zig.Sample(words.w2[i], fb);
      s += z, s2 += z * z, s3 += z * z * z, s4 += z * z * z * z;
      const double u = 0.5 * std::erfc(-z / std::sqrt(2.0));
      ++counts[std::min(bins - 1, static_cast<int>(u * bins))];
    }
  }
  const double nd = static_cast<double>(n);
  EXPECT_NEAR(s / nd, 0.0, 3 * std::sqrt(1.0 / nd));
  EXPECT_NEAR(s2 / nd, 1.0, 3 * std::sqrt(2.0 / nd));
  EXPECT_NEAR(s3 / nd, 0.0, 3 * std::sqrt(15.0 / nd));
  EXPECT_NEAR(s4 / nd, 3.0, 3 * std::sqrt(96.0 / nd));
  double chi2 = 0;
  for (int64_t c : counts) chi2 += (c - nd / bins) * (c - nd / bins) / (nd / bins);
  EXPECT_LT(chi2, ChiSquareCritical(bins - 1));
  // The tails beyond the ziggurat's base strip are drawn too.
  EXPECT_GT(counts[0] + counts[bins - 1], 0);
}

}  // namespace
}  // namespace starsim
