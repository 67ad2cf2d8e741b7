#include "optics/sampled_epsf.h"

#include <cmath>

namespace starsim::optics {
namespace {

// β₃ weights of the coefficients at −1, 0, 1, 2 past floor(t), and their
// derivatives in t.
void Weights(double t, double w[4], double dw[4]) {
  const double t2 = t * t, t3 = t2 * t, u = 1 - t;
  w[0] = u * u * u / 6, w[1] = (3 * t3 - 6 * t2 + 4) / 6, w[2] = (-3 * t3 + 3 * t2 + 3 * t + 1) / 6, w[3] = t3 / 6;
  dw[0] = -0.5 * u * u, dw[1] = 1.5 * t2 - 2 * t, dw[2] = -1.5 * t2 + t + 0.5, dw[3] = 0.5 * t2;
}

// In-place 1-D cubic B-spline prefilter of n values at stride `stride`,
// mirror boundary (causal init from the mirrored sum, Unser's algorithm).
void Prefilter1d(float* v, int n, int stride) {
  const double z = std::sqrt(3.0) - 2.0, gain = (1 - z) * (1 - 1 / z);
  std::vector<double> c(n);
  for (int k = 0; k < n; ++k) c[k] = v[static_cast<size_t>(k) * stride] * gain;
  double sum = c[0], zk = z;
  for (int k = 1; k < n && std::fabs(zk) > 1e-12; ++k) sum += zk * c[k], zk *= z;
  c[0] = sum;
  for (int k = 1; k < n; ++k) c[k] += z * c[k - 1];
  c[n - 1] = z / (z * z - 1) * (z * c[n - 2] + c[n - 1]);
  for (int k = n - 2; k >= 0; --k) c[k] = z * (c[k + 1] - c[k]);
  for (int k = 0; k < n; ++k) v[static_cast<size_t>(k) * stride] = static_cast<float>(c[k]);
}

}  // namespace

double SampledEpsf::Value(int c, double dx_px, double dy_px, double* de_ddx, double* de_ddy) const {
  *de_ddx = *de_ddy = 0.0;
  const std::vector<float>& k = coeff[c];
  if (k.empty()) return 0.0;
  const int s = samples_per_px, n = 2 * half_samples + 1;
  const double u = dx_px * s + half_samples, v = dy_px * s + half_samples;
  const int iu = static_cast<int>(std::floor(u)), iv = static_cast<int>(std::floor(v));
  if (iu < 1 || iv < 1 || iu + 2 >= n || iv + 2 >= n) return 0.0;
  double wu[4], dwu[4], wv[4], dwv[4];
  Weights(u - iu, wu, dwu);
  Weights(v - iv, wv, dwv);
  double f = 0, fu = 0, fv = 0;
  for (int b = 0; b < 4; ++b) {
    const float* row = k.data() + static_cast<size_t>(iv - 1 + b) * n + (iu - 1);
    double r = 0, ru = 0;
    for (int a = 0; a < 4; ++a) r += wu[a] * row[a], ru += dwu[a] * row[a];
    f += wv[b] * r, fu += wv[b] * ru, fv += dwv[b] * r;
  }
  *de_ddx = fu * s, *de_ddy = fv * s;
  return f;
}

void PrefilterCubicBSpline(int n, std::vector<float>* samples) {
  for (int j = 0; j < n; ++j) Prefilter1d(samples->data() + static_cast<size_t>(j) * n, n, 1);
  for (int i = 0; i < n; ++i) Prefilter1d(samples->data() + i, n, n);
}

}  // namespace starsim::optics
