#include "scenarios/run_sky.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "detector/exr_io.h"
#include "detector/fits_io.h"
#include "detector/png_io.h"
#include "optics/seidel.h"
#include "optics/spectrum.h"
#include "scenarios/observation_section.h"
#include "scenarios/version.h"
#include "sim/truth_io.h"
#include "sim/wcs.h"

namespace starsim::scenarios {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

sim::Catalog LoadCatalog(const SkyScenario& sc) {
  if (sc.catalog_source == "embedded") return sim::LoadEmbeddedCatalog();
  return sim::ReadCatalogFile(sc.catalog_source, sc.catalog_format);
}

optics::SeidelLens LensOf(const PsfSpec& p) {
  optics::SeidelLens lens;
  lens.w = {p.w020_m, p.w040_m, p.w131_m, p.w222_m, p.w220_m, p.w311_m};
  lens.obscuration = p.obscuration;
  lens.vignetting = p.vignetting;
  return lens;
}

// The Seidel lens's distortion W311 moves the chief ray: it joins the camera's
// distortion as the equivalent Brown–Conrady k1, so the truth positions, the
// WCS (TAN-SIP) and the PSF agree.
SkyScenario WithLensDistortion(SkyScenario sc) {
  if (sc.psf.model == "seidel") {
    sc.camera.distortion = optics::DistortionWithSeidelW311(sc.camera, sc.psf.w311_m, sc.source_name);
  }
  return sc;
}

std::unique_ptr<optics::Psf> MakePsf(const SkyScenario& sc, const optics::Camera& camera,
                                     const detector::DetectorParams& det) {  // sc with the lens distortion
  if (sc.psf.model == "seidel") {
    optics::SeidelPsfOptions options;
    options.threads = sc.threads;
    options.source = sc.source_name;
    auto psf = std::make_unique<optics::SeidelPsf>(LensOf(sc.psf), camera, det.qe, options);
    if (!psf->info().note.empty()) std::fprintf(stderr, "starsim: psf: %s\n", psf->info().note.c_str());
    return psf;
  }
  std::array<optics::BivariateNormal, 3> shape;
  if (sc.psf.sigma_x_px > 0 && sc.psf.sigma_y_px > 0) {
    shape.fill({sc.psf.sigma_x_px, sc.psf.sigma_y_px, sc.psf.rho});
  } else if (sc.psf.sigma_px > 0) {
    shape.fill({sc.psf.sigma_px, sc.psf.sigma_px, 0.0});
  } else {
    // Diffraction at each channel's effective wavelength for a solar-colour star.
    const auto wavelength_nm = optics::EffectiveWavelengthNm(optics::StarPhotonIrradiance(0.0, 0.65), det.qe);
    shape = optics::GaussianPsfFromDefocus(sc.psf.defocus_m, camera.f_number(), camera.params().pitch_m,
                                           wavelength_nm, sc.psf.extra_sigma_px);
  }
  return std::make_unique<optics::GaussianPsf>(shape);
}

std::string FrameStem(const SkyScenario& sc, uint64_t frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%04llu", static_cast<unsigned long long>(frame));
  return sc.output.prefix + buf;
}

nlohmann::json TruthJson(const SkyPipeline& p, const sim::SkyFrame& f, const sim::WcsSummary& wcs) {
  const SkyScenario& sc = p.scenario();
  const sim::Attitude attitude = p.scene().attitude;
  const Eigen::Quaterniond q = attitude.q_sensor_from_icrs();
  double ra, dec, roll;
  attitude.ToRaDecRoll(&ra, &dec, &roll);
  const auto& cam = p.camera().params();
  const auto& det = sc.detector;
  nlohmann::json j;
  j["software"] = {{"name", "starsim"}, {"version", kVersion}, {"git", kGitDescribe}};
  j["scenario"] = {{"source", sc.source_name}, {"hash_fnv1a64", ScenarioHash(sc)}, {"seed", sc.seed},
                   {"frame", f.frame.meta.frame_index}};
  j["catalog"] = {{"name", p.catalog().name}, {"epoch", p.catalog().epoch}, {"frame", "ICRS"},
                  {"source", p.catalog().source_path}, {"stars_on_detector", f.stars.size()}};
  j["attitude"] = {{"q_sensor_from_icrs_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                   {"quaternion_convention", "Hamilton, scalar first; u_sensor = q u_icrs q*"},
                   {"boresight_ra_deg", ra * kDegPerRad}, {"boresight_dec_deg", dec * kDegPerRad},
                   {"roll_deg", roll * kDegPerRad},
                   {"roll_convention", "angle of image +y (down the rows) from celestial north through east"}};
  j["camera"] = {{"width_px", cam.width_px}, {"height_px", cam.height_px}, {"pitch_m", cam.pitch_m},
                 {"focal_length_m", cam.focal_length_m}, {"aperture_diameter_m", cam.aperture_diameter_m},
                 {"principal_point_px", {cam.principal_x_px, cam.principal_y_px}},
                 {"optics_transmission", cam.optics_transmission},
                 {"distortion", {{"model", static_cast<int>(cam.distortion.model)}, {"k", cam.distortion.k},
                                 {"k1", cam.distortion.k1}, {"k2", cam.distortion.k2}, {"k3", cam.distortion.k3},
                                 {"p1", cam.distortion.p1}, {"p2", cam.distortion.p2},
                                 {"center_px", {cam.distortion.center_x_px, cam.distortion.center_y_px}},
                                 {"radius_unit", "distance / focal length in pixels"}}}};
  j["detector"] = {{"bayer", detector::BayerPatternName(det.bayer)}, {"adc_bits", det.adc_bits},
                   {"gain_dn_per_e", det.gain_dn_per_e}, {"full_well_e", det.full_well_e},
                   {"black_level_dn", det.black_level_dn}, {"read_noise_e", det.read_noise_e},
                   {"dark_current_e_per_s", det.dark_current_e_per_s}, {"temperature_c", det.temperature_c}};
  if (sc.psf.model == "seidel") {
    j["psf"] = {{"model", "seidel"}, {"units", "metres of optical path difference (Hopkins W_klm)"},
                {"w020_m", sc.psf.w020_m}, {"w040_m", sc.psf.w040_m}, {"w131_m", sc.psf.w131_m},
                {"w222_m", sc.psf.w222_m}, {"w220_m", sc.psf.w220_m}, {"w311_m", sc.psf.w311_m},
                {"obscuration", sc.psf.obscuration}, {"vignetting", sc.psf.vignetting},
                {"field_height", "ideal radius from the principal point / radius of the farthest detector corner"}};
  } else {
    j["psf"] = {{"model", "gaussian"}, {"defocus_m", sc.psf.defocus_m}, {"extra_sigma_px", sc.psf.extra_sigma_px},
                {"sigma_px", sc.psf.sigma_px}, {"sigma_x_px", sc.psf.sigma_x_px}, {"sigma_y_px", sc.psf.sigma_y_px},
                {"rho", sc.psf.rho}};
  }
  j["exposure_s"] = sc.exposure_s;
  j["sky_background_e_per_px"] = f.sky_e_per_px;
  j["window_px"] = {f.frame.meta.origin_x_px, f.frame.meta.origin_y_px, f.frame.width(), f.frame.height()};
  j["pixel_convention"] = "continuous; centre of pixel (i, j) at (i + 0.5, j + 0.5); FITS = +0.5";
  j["wcs"] = {{"sip", wcs.sip}, {"sip_order", wcs.sip_order},
              {"max_forward_residual_px", wcs.max_forward_residual_px},
              {"max_inverse_residual_px", wcs.max_inverse_residual_px}};
  return j;
}

}  // namespace

std::shared_ptr<const SkyCatalog> LoadSkyCatalog(const SkyScenario& scenario) {
  auto out = std::make_shared<SkyCatalog>();
  out->catalog = LoadCatalog(scenario);
  out->index = std::make_unique<sim::StarIndex>(out->catalog);
  return out;
}

std::shared_ptr<const optics::Psf> MakeSkyPsf(const SkyScenario& scenario) {
  const SkyScenario sc = WithLensDistortion(scenario);
  return MakePsf(sc, optics::Camera(sc.camera), sc.detector);
}

sim::SkyScene SceneOf(const SkyScenario& sc) {
  sim::SkyScene scene;
  scene.attitude = ScenarioAttitude(sc);
  scene.exposure_s = sc.exposure_s;
  scene.render_mag_limit = sc.catalog_mag_limit;
  scene.sky_background_vmag_per_arcsec2 = sc.sky_background_vmag_per_arcsec2;
  return scene;
}

SkyPipeline::SkyPipeline(const SkyScenario& scenario)
    : SkyPipeline(scenario, LoadSkyCatalog(scenario), MakeSkyPsf(scenario), detector::DetectorModel(scenario.detector)) {}

SkyPipeline::SkyPipeline(const SkyScenario& scenario, std::shared_ptr<const SkyCatalog> catalog,
                         std::shared_ptr<const optics::Psf> psf, const detector::DetectorModel& detector)
    : scenario_(WithLensDistortion(scenario)),
      catalog_(std::move(catalog)),
      camera_(scenario_.camera),
      psf_(std::move(psf)),
      detector_(detector),
      scene_(SceneOf(scenario_)) {
  renderer_ = std::make_unique<sim::SkyRenderer>(catalog_->catalog, *catalog_->index, camera_, *psf_, detector_);
  ApplyObservation(scenario_, catalog_->catalog, 0, &scene_);
}

sim::SkyFrame SkyPipeline::RenderFrame(uint64_t frame_index) const {
  if (!scenario_.observation) return RenderScene(scene_, 0, frame_index, scenario_.threads);
  sim::SkyScene scene = scene_;  // frame k at t0 + k·frame_interval_s
  ApplyObservation(scenario_, catalog_->catalog, frame_index, &scene);
  sim::SkyFrame f = RenderScene(scene, 0, frame_index, scenario_.threads);
  f.frame.meta.timestamp_utc = FrameStartUtc(scenario_, frame_index);
  return f;
}

sim::SkyFrame SkyPipeline::RenderScene(const sim::SkyScene& scene, uint64_t trial, uint64_t frame_index, int threads) const {
  sim::RenderRequest req;
  req.seed = scenario_.seed;
  req.trial = trial;
  req.frame = frame_index;
  req.threads = threads;
  req.window = scenario_.window;
  sim::SkyFrame f = renderer_->Render(scene, req);
  f.frame.meta.camera_model = "thesis-class 5 MP GRBG CMOS (starsim model)";
  f.frame.meta.extra["SCENHASH"] = ScenarioHash(scenario_);
  f.frame.meta.extra["SEED"] = std::to_string(scenario_.seed);
  return f;
}

void SkyPipeline::WriteFrame(const sim::SkyFrame& f, const std::filesystem::path& out_dir) const {
  const std::string stem = FrameStem(scenario_, static_cast<uint64_t>(f.frame.meta.frame_index));
  const OutputSpec& o = scenario_.output;
  sim::WcsSummary wcs;
  auto wcs_cards = sim::MakeWcsCards(camera_, scene_.attitude, f.frame.meta.origin_x_px,
                                     f.frame.meta.origin_y_px, &wcs);
  nlohmann::json truth = TruthJson(*this, f, wcs);
  const auto place = FrameApparentPlace(scenario_, catalog_->catalog, static_cast<uint64_t>(f.frame.meta.frame_index));
  if (place) {
    truth["observation"] = ObservationTruthJson(scenario_, *place, catalog_->catalog, scene_.attitude);
    for (auto& card : ObservationFitsCards(scenario_, *place)) wcs_cards.push_back(std::move(card));
  }
  if (o.fits) detector::WriteFits(out_dir / (stem + ".fits"), f.frame, wcs_cards);
  if (o.exr) {
    detector::WriteExr(out_dir / (stem + ".exr"), f.frame,
                       {{"expected_e", &f.expected_e}, {"expected_star_e", &f.expected_star_e}},
                       {{"starsim_truth_json", truth.dump()}});
  }
  if (o.png16) detector::WritePng16(out_dir / (stem + ".png"), f.frame.dn);
  if (o.preview) {
    detector::PreviewOptions preview;
    // Black at the sky (median), white near the brightest stars: the noise
    // floor stays dark and faint stars show.
    preview.low_percentile = 50.0;
    preview.high_percentile = 99.99;
    if (o.preview_markers) {
      for (const auto& s : f.stars) {
        if (s.expected_e[1] * 0.05 < 5.0 * scenario_.detector.read_noise_e) continue;  // mark visible stars only
        preview.markers.push_back({s.x_px - f.frame.meta.origin_x_px, s.y_px - f.frame.meta.origin_y_px, 8.0});
      }
    }
    detector::WritePreviewPng8(out_dir / (stem + "_preview.png"), f.frame.dn, preview);
  }
  if (o.truth) {
    sim::WriteTruthCsv(out_dir / (stem + "_truth.csv"), catalog_->catalog, f.stars,
                       {"scenario hash " + ScenarioHash(scenario_) + ", seed " + std::to_string(scenario_.seed) +
                        ", frame " + std::to_string(f.frame.meta.frame_index) + ", starsim " + kVersion},
                       place ? &*place : nullptr, scenario_.observation && scenario_.observation->apparent_place);
    WriteTextAtomically(out_dir / (stem + "_truth.json"), truth.dump(2) + "\n");
  }
}

RunSummary RunSkyScenario(const SkyScenario& scenario, const std::filesystem::path& out_dir,
                          const std::function<void(int, int)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  EnsureWritableDirectory(out_dir);
  const SkyPipeline pipeline(scenario);
  RunSummary summary;
  for (int i = 0; i < scenario.frames; ++i) {
    pipeline.WriteFrame(pipeline.RenderFrame(static_cast<uint64_t>(i)), out_dir);
    ++summary.frames_written;
    if (progress) progress(i + 1, scenario.frames);
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace starsim::scenarios
