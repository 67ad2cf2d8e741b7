#include "studies/pipeline_cache.h"

#include <yaml-cpp/yaml.h>

namespace starsim::studies {
namespace {

std::string Emit(const YAML::Node& node) {
  YAML::Emitter e;
  e << node;
  return e.c_str();
}

}  // namespace

template <typename T, typename Build>
std::shared_ptr<const T> PipelineCache::Get(Entries<T>& entries, const std::string& key, Build build) {
  for (auto it = entries.begin(); it != entries.end(); ++it) {
    if (it->first == key) {
      entries.splice(entries.begin(), entries, it);
      return entries.front().second;
    }
  }
  entries.emplace_front(key, build());
  if (entries.size() > capacity_) entries.pop_back();
  return entries.front().second;
}

std::unique_ptr<SkyPipeline> PipelineCache::Make(const SkyScenario& sc) {
  const YAML::Node root = YAML::Load(sc.canonical_text);
  const std::string catalog_key = Emit(root["catalog"]);
  const std::string psf_key = Emit(root["camera"]) + "\n" + Emit(root["psf"]);
  const std::string detector_key = Emit(root["detector"]);
  std::lock_guard<std::mutex> lock(mutex_);
  auto catalog = Get(catalogs_, catalog_key, [&] { return LoadSkyCatalog(sc); });
  auto psf = Get(psfs_, psf_key, [&] { return MakeSkyPsf(sc); });
  auto detector = Get(detectors_, detector_key, [&] { return std::make_shared<const detector::DetectorModel>(sc.detector); });
  auto pipe = std::make_unique<SkyPipeline>(sc, std::move(catalog), std::move(psf), *detector);
  // The stars' electron rates depend on the catalog, the camera and the QE.
  auto rates = Get(rates_, catalog_key + "\n" + Emit(root["camera"]) + "\n" + Emit(root["detector"]),
                   [&] { return std::make_shared<const RateTable>(pipe->renderer().ElectronRateTable(sc.threads)); });
  pipe->UseRateTable(std::move(rates));
  return pipe;
}

}  // namespace starsim::studies
