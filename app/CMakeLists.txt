# The starsim executable: main, the command table, one file per command.
add_executable(starsim starsim_main.cc render_command.cc psf_map_command.cc lab_command.cc study_command.cc
  detector_commands.cc calibrate_command.cc calibrate_lens_command.cc run_command.cc capture_command.cc
  centroid_command.cc solve_command.cc)
target_link_libraries(starsim PRIVATE starsim::studies CLI11::CLI11 starsim_warnings)
