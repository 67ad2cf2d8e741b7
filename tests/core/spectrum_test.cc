// Radiometry: zero point, colour temperature and synthetic photometry.
#include "core/spectrum.h"

#include <cmath>

#include <gtest/gtest.h>

namespace starsim {
namespace {

int GridIndex(double nm) { return static_cast<int>(std::lround((nm - WavelengthGrid::kMinNm) / WavelengthGrid::kStepNm)); }

TEST(Spectrum, BallesterosTemperatureOfTheSun) {
  // B−V = 0.65 gives 5778 K in Ballesteros (2012), eq. 14.
  EXPECT_NEAR(BlackbodyTemperatureFromBv(0.65), 5778.0, 5.0);
  EXPECT_GT(BlackbodyTemperatureFromBv(-0.2), BlackbodyTemperatureFromBv(1.5));
}

TEST(Spectrum, SyntheticPhotometryRecoversV) {
  for (double bv : {-0.3, 0.0, 0.65, 1.6}) {
    for (double v : {-1.44, 0.0, 4.0, 8.0}) {
      const Spectrum n = StarPhotonIrradiance(v, bv);
      const double v_back = -2.5 * std::log10(IntegrateProduct(n, JohnsonVResponse()) /
                                              IntegrateProduct(VZeroPointPhotonIrradiance(), JohnsonVResponse()));
      EXPECT_NEAR(v_back, v, 1e-12);
    }
  }
}

TEST(Spectrum, ZeroPointIsAThousandPhotonsPerSquareCentimetrePerAngstrom) {
  // Bessell, Castelli & Plez (1998): f_λ = 3.631e-11 W m⁻² nm⁻¹ at V = 0,
  // i.e. 1.005e8 photons s⁻¹ m⁻² nm⁻¹ at 550 nm (≈ 1005 photons cm⁻² s⁻¹ Å⁻¹).
  const double n550 = VZeroPointPhotonIrradiance()[GridIndex(550)];
  EXPECT_NEAR(n550, 3.631e-11 * 550e-9 / (6.62607015e-34 * 299792458.0), 1e-3 * n550);
  // An A0 star (B−V = 0) of V = 0 has about that photon density inside V;
  // the blackbody shape differs from the flat reference by a few per cent.
  const Spectrum vega = StarPhotonIrradiance(0.0, 0.0);
  EXPECT_NEAR(vega[GridIndex(545)] / n550, 1.0, 0.05);
}

TEST(Spectrum, ElectronRateIsPupilTimesTransmissionTimesQeIntegral) {
  QuantumEfficiency flat;
  for (auto& ch : flat.channel) ch = JohnsonVResponse();
  // With QE = S_V, the rate is A τ ∫ n_0 S_V 10^(−0.4 V) by construction of V.
  const double area = M_PI * 0.003 * 0.003;
  const auto rate = ElectronRatePerChannel(StarPhotonIrradiance(2.5, 1.0), flat, area, 0.85);
  const double expected = area * 0.85 * std::pow(10.0, -1.0) *
                          IntegrateProduct(VZeroPointPhotonIrradiance(), JohnsonVResponse());
  for (double r : rate) EXPECT_NEAR(r, expected, 1e-9 * expected);
  // Magnitude scaling: 5 mag = factor 100.
  const auto faint = ElectronRatePerChannel(StarPhotonIrradiance(7.5, 1.0), flat, area, 0.85);
  EXPECT_NEAR(rate[1] / faint[1], 100.0, 1e-9);
}

TEST(Spectrum, DefaultQeOrdersChannelsByWavelength) {
  const auto qe = QuantumEfficiency::Default();
  const auto l = EffectiveWavelengthNm(StarPhotonIrradiance(0, 0.65), qe);
  EXPECT_GT(l[0], l[1]);
  EXPECT_GT(l[1], l[2]);
  // A red star gives relatively more red electrons than a blue one.
  const double pupil = 2.8e-5;
  const auto red = ElectronRatePerChannel(StarPhotonIrradiance(0, 1.5), qe, pupil, 1.0);
  const auto blue = ElectronRatePerChannel(StarPhotonIrradiance(0, -0.2), qe, pupil, 1.0);
  EXPECT_GT(red[0] / red[2], blue[0] / blue[2]);
}

}  // namespace
}  // namespace starsim
