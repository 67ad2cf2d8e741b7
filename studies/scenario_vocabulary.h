// The scenario types the study layer sweeps, renders and records
// (studies/scenario_vocabulary.h): studies build on scenarios, never the
// other way round.
#pragma once

#include "scenarios/run_sky.h"
#include "scenarios/scenario.h"
#include "scenarios/yaml_section.h"

namespace starsim::studies {

using scenarios::DefaultSkyScenario;
using scenarios::LoadScenarioYaml;
using scenarios::OutputSpec;
using scenarios::ParseSkyScenario;
using scenarios::ScenarioHash;
using scenarios::Section;
using scenarios::SceneOf;
using scenarios::SkyCatalog;
using scenarios::SkyPipeline;
using scenarios::SkyScenario;

}  // namespace starsim::studies
