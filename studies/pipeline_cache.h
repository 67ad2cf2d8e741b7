// Sky pipelines for many trials from a few shared parts (studies/pipeline_cache.h).
//
// A study's trials differ in a few keys; the costly parts of a pipeline —
// the catalog and its index, the PSF table, the detector's fixed-pattern
// maps — are built once per distinct catalog section, camera + psf
// sections, and detector section, and kept in a small LRU cache. Sweeping a
// detector or lens key over a continuous distribution rebuilds that part in
// every trial (grid or list axes do not).
#pragma once

#include <array>
#include <list>
#include <vector>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "studies/scenario_vocabulary.h"

namespace starsim::studies {

class PipelineCache {
 public:
  explicit PipelineCache(size_t capacity = 8) : capacity_(capacity) {}
  // Thread-safe; parts are built under the cache's lock.
  std::unique_ptr<SkyPipeline> Make(const SkyScenario& scenario);

 private:
  template <typename T>
  using Entries = std::list<std::pair<std::string, std::shared_ptr<const T>>>;
  template <typename T, typename Build>
  std::shared_ptr<const T> Get(Entries<T>& entries, const std::string& key, Build build);

  size_t capacity_;
  std::mutex mutex_;
  Entries<SkyCatalog> catalogs_;
  Entries<optics::Psf> psfs_;
  Entries<detector::DetectorModel> detectors_;
  using RateTable = std::vector<std::array<double, 3>>;
  Entries<RateTable> rates_;
};

}  // namespace starsim::studies
