# Peer tests: outside tools (astrometry.net, Source Extractor, astropy) judge
# starsim's frames against its truth files. Label `peer`; exit 77 = skipped
# because a tool is missing (never under CI, where that fails instead).
foreach(name solve_field solve_field_apparent source_extractor wcs_astropy star_id_peer)
  add_test(NAME peer/${name}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.py $<TARGET_FILE:starsim>)
  set_tests_properties(peer/${name} PROPERTIES LABELS peer SKIP_RETURN_CODE 77 TIMEOUT 600
    ENVIRONMENT "${STARSIM_TEST_ENVIRONMENT}")
endforeach()
# Apparent places against astropy (issue 19): a small tool prints sim::ApparentPlace's
# result for the star, instant and observer on each input line.
add_executable(apparent_place_tool apparent_place_tool.cc)
target_link_libraries(apparent_place_tool PRIVATE starsim::sim starsim_warnings)
add_test(NAME peer/apparent_astropy
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apparent_astropy_test.py $<TARGET_FILE:starsim>
          $<TARGET_FILE:apparent_place_tool>)
set_tests_properties(peer/apparent_astropy PROPERTIES LABELS peer SKIP_RETURN_CODE 77 TIMEOUT 600
  ENVIRONMENT "${STARSIM_TEST_ENVIRONMENT}")
