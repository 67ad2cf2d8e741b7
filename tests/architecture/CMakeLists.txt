# The include graph follows docs/design.md's folder table (include_graph_test.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture/include_graph
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/include_graph_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture/include_graph PROPERTIES LABELS unit)
