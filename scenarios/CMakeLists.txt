# Embed the default scenario text into the binary.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/default_sky.yaml STARSIM_DEFAULT_SCENARIO_TEXT)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/detector-calibration.yaml STARSIM_DETECTOR_CALIBRATION_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS default_sky.yaml detector-calibration.yaml)
configure_file(embedded_scenarios.cc.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cc @ONLY)
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/scenarios/version.h @ONLY)

starsim_add_library(scenarios
  SRCS scenario.cc camera_section.cc psf_section.cc detector_section.cc run_sky.cc detector_calibration.cc
       ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cc
  PUBLIC_DEPS starsim::sim starsim::detector starsim::optics starsim::core yaml-cpp
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
target_include_directories(starsim_scenarios PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
# The lab rig (docs/lab.md): its scenario code, embedded default rig and command.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/default_lab.yaml STARSIM_DEFAULT_LAB_TEXT)
configure_file(lab_embedded.cc.in ${CMAKE_CURRENT_BINARY_DIR}/lab_embedded.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS default_lab.yaml)
target_sources(starsim_scenarios PRIVATE study_spec.cc study.cc study_report.cc dataset.cc pipeline_cache.cc)
target_sources(starsim_scenarios PRIVATE lab_scenario.cc lab_calibrate.cc ${CMAKE_CURRENT_BINARY_DIR}/lab_embedded.cc)
target_link_libraries(starsim_scenarios PUBLIC starsim::calib nlohmann_json::nlohmann_json)

# The starsim command links every library, so it lives at the top of the
# dependency chain (here), not in sim/.
add_executable(starsim starsim_main.cc render_command.cc)
target_link_libraries(starsim PRIVATE starsim::scenarios CLI11::CLI11 starsim_warnings)
# Each command adds its own file here.
target_sources(starsim PRIVATE psf_map_command.cc)
target_sources(starsim PRIVATE lab_command.cc)
target_sources(starsim PRIVATE study_command.cc centroid_study.cc)
target_sources(starsim PRIVATE detector_commands.cc)
target_link_libraries(starsim PRIVATE starsim::calib)
target_sources(starsim PRIVATE calibrate_command.cc run_command.cc)
target_sources(starsim_scenarios PRIVATE lens_survey.cc)  # lens survey (docs/lens_survey.md)
target_sources(starsim PRIVATE calibrate_lens.cc)
target_sources(starsim PRIVATE capture_command.cc centroid_command.cc)
target_sources(starsim PRIVATE solve_command.cc)  # star identification (docs/star_id.md)
