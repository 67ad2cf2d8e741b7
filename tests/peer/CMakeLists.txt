# Peer tests: outside tools (astrometry.net, Source Extractor, astropy) judge
# starsim's frames against its truth files. Label `peer`; exit 77 = skipped
# because a tool is missing (never under CI, where that fails instead).
foreach(name solve_field source_extractor wcs_astropy star_id_peer)
  add_test(NAME peer/${name}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.py $<TARGET_FILE:starsim>)
  set_tests_properties(peer/${name} PROPERTIES LABELS peer SKIP_RETURN_CODE 77 TIMEOUT 600
    ENVIRONMENT "${STARSIM_TEST_ENVIRONMENT}")
endforeach()
