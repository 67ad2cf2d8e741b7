add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE starsim::scenarios benchmark::benchmark starsim_warnings)
