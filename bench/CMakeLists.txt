# One shared main() (bench_main.cc) for every benchmark.
add_library(starsim_bench_main STATIC bench_main.cc)
target_link_libraries(starsim_bench_main PUBLIC starsim::core benchmark::benchmark PRIVATE starsim_warnings)

add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE starsim::scenarios starsim_bench_main starsim_warnings)
add_executable(detector_bench detector_bench.cc)
target_link_libraries(detector_bench PRIVATE starsim::scenarios starsim_bench_main starsim_warnings)
add_executable(lab_bench lab_bench.cc)
target_link_libraries(lab_bench PRIVATE starsim::scenarios starsim_bench_main starsim_warnings)
add_executable(centroid_bench centroid_bench.cc)
target_link_libraries(centroid_bench PRIVATE starsim::calib starsim_bench_main starsim_warnings)
add_executable(psf_bench psf_bench.cc)
target_link_libraries(psf_bench PRIVATE starsim::scenarios starsim_bench_main starsim_warnings)
