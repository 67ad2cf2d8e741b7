// The `observation:`, `observer:` and `apparent_place:` keys of a sky
// scenario and what each frame makes of them (scenarios/observation_section.h;
// keys in docs/scenario.md, physics in sim/observation.h, sim/apparent_place.h).
//
// Without `observation:` nothing here changes a frame or its files.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "detector/fits_io.h"
#include "scenarios/yaml_section.h"
#include "sim/apparent_place.h"
#include "sim/catalog.h"
#include "sim/observation.h"
#include "sim/sky_renderer.h"

namespace starsim::scenarios {

struct SkyScenario;

// Reads the three top-level keys from `top`; std::nullopt without
// `observation:` (then `observer:` and `apparent_place:` are refused). frames
// and exposure_s bound the last frame's time (it must stay within 1972..2100).
std::optional<sim::Observation> ParseObservation(Section& top, int frames);

// The apparent-place parameters of frame `frame` (its instant and observer
// state), or std::nullopt without an observation.
std::optional<sim::ApparentPlace> FrameApparentPlace(const SkyScenario& sc, const sim::Catalog& catalog,
                                                     uint64_t frame);

// Sets scene->apparent_place for frame `frame` when the scenario draws apparent places.
void ApplyObservation(const SkyScenario& sc, const sim::Catalog& catalog, uint64_t frame, sim::SkyScene* scene);

// The exposure start of frame `frame` (ISO 8601 UTC, for DATE-OBS), empty without an observation.
std::string FrameStartUtc(const SkyScenario& sc, uint64_t frame);

// The truth JSON's "observation" object: times, observer state, which place
// is drawn, and the boresight's apparent-minus-catalog shift.
nlohmann::json ObservationTruthJson(const SkyScenario& sc, const sim::ApparentPlace& place,
                                    const sim::Catalog& catalog, const sim::Attitude& attitude);

// FITS cards: MJD-OBS, DATE-AVG, MJD-AVG, TIMESYS, the observer's GCRS state
// and a comment that the WCS maps pixels to apparent directions.
std::vector<detector::FitsCard> ObservationFitsCards(const SkyScenario& sc, const sim::ApparentPlace& place);

}  // namespace starsim::scenarios
