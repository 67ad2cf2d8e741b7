// Cost of the apparent place per frame (issue 19): the stars of the default
// field (Orion, 27° x 20°, V <= 8) projected at their catalog places and at
// their apparent places for a 550-km orbit, and the parameters of one
// instant and observer (eraApcs, eraEpv00) alone.
//   ./build/bench/apparent_bench
#include <benchmark/benchmark.h>

#include "optics/psf.h"
#include "core/units.h"
#include "sim/apparent_place.h"
#include "sim/sky_renderer.h"
#include "sim/star_index.h"

namespace {

using namespace starsim;

struct Field {
  sim::Catalog catalog = sim::LoadEmbeddedCatalog();
  sim::StarIndex index{catalog};
  optics::Camera camera{optics::CameraParams{}};
  optics::GaussianPsf psf{{optics::BivariateNormal{1.2, 1.2, 0.0}, optics::BivariateNormal{1.2, 1.2, 0.0},
                           optics::BivariateNormal{1.2, 1.2, 0.0}}};
  detector::DetectorModel detector{detector::DetectorParams{}.WithoutFixedPattern()};
  sim::SkyRenderer renderer{catalog, index, camera, psf, detector};
  sim::SkyScene scene;
  sim::Instant t = *sim::InstantFromUtc(2025, 3, 20, 12, 0, 0.0);
  sim::CircularOrbit orbit;
  Field() {
    scene.attitude = sim::Attitude::FromRaDecRoll(83.8 * kRadPerDeg, -1.0 * kRadPerDeg, 180 * kRadPerDeg);
    orbit.altitude_m = 550e3;
  }
};

Field& TheField() {
  static Field f;
  return f;
}

void BM_ProjectStars(benchmark::State& state) {
  Field& f = TheField();
  sim::SkyScene scene = f.scene;
  if (state.range(0)) scene.apparent_place.emplace(f.t, f.orbit.StateAt(0), f.catalog.astrometry_epoch_jyear);
  size_t n = 0;
  for (auto _ : state) {
    const auto stars = f.renderer.ProjectStars(scene, 20.0);
    n = stars.size();
    benchmark::DoNotOptimize(stars.data());
  }
  state.counters["stars"] = static_cast<double>(n);
}
BENCHMARK(BM_ProjectStars)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_ApparentPlaceSetup(benchmark::State& state) {
  Field& f = TheField();
  for (auto _ : state) {
    sim::ApparentPlace ap(f.t, f.orbit.StateAt(0), 2000.0);
    benchmark::DoNotOptimize(&ap);
  }
}
BENCHMARK(BM_ApparentPlaceSetup)->Unit(benchmark::kMicrosecond);

// Per star with full space motion (eraPmsafe): Arcturus-like.
void BM_ApparentPlaceMovingStar(benchmark::State& state) {
  Field& f = TheField();
  const sim::ApparentPlace ap(f.t, f.orbit.StateAt(0), 1991.25);
  sim::Star s;
  s.astrometry_ra_rad = 213.9 * kRadPerDeg, s.astrometry_dec_rad = 19.2 * kRadPerDeg;
  s.pm_ra_cosdec_rad_per_yr = -1.093 / 206264.8, s.pm_dec_rad_per_yr = -2.0 / 206264.8;
  s.parallax_rad = 0.08885 / 206264.8, s.radial_velocity_km_per_s = -5.2;
  for (auto _ : state) benchmark::DoNotOptimize(ap.Of(s));
}
BENCHMARK(BM_ApparentPlaceMovingStar)->Unit(benchmark::kMicrosecond);

}  // namespace
