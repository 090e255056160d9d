# The accuracy harness: a library (tested in tests/) and its app.
add_library(ciscal_bench STATIC
  accuracy_sweep.cc
  bench_methods.cc
  distortion_sweep.cc
  parallel_for.cc
  registration_sweep.cc
)
target_link_libraries(ciscal_bench
  PUBLIC ciscal_pa1 ciscal_solvers ciscal_sim
  PRIVATE glog::glog ciscal_warnings)
find_package(Threads REQUIRED)
target_link_libraries(ciscal_bench PUBLIC Threads::Threads)

# PA2 navigation against the truth and the error budget's coverage.
target_sources(ciscal_bench PRIVATE pa2_sweep.cc)
target_link_libraries(ciscal_bench PUBLIC ciscal_pa2)

add_executable(accuracy accuracy.cc)
target_link_libraries(accuracy PRIVATE ciscal_bench ciscal_app_main
                      ciscal_warnings)
# Speed benchmarks with Google Benchmark, skipped when it is not installed.
if(CISCAL_BUILD_BENCH)
  find_package(benchmark QUIET)
endif()
if(CISCAL_BUILD_BENCH AND NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: speed_bench is not built "
          "(install libbenchmark-dev to build it)")
elseif(CISCAL_BUILD_BENCH)
  add_executable(speed_bench speed_bench.cc)
  target_link_libraries(speed_bench PRIVATE ciscal_bench ciscal_app_main
                        benchmark::benchmark ciscal_warnings)
  target_compile_definitions(speed_bench PRIVATE
    CISCAL_SYNTH_A_ROOT="${PROJECT_SOURCE_DIR}/data/synth-a")
  # The shared real recording.
  target_compile_definitions(speed_bench PRIVATE
    CISCAL_REAL_PIVOT_DIR="${PROJECT_SOURCE_DIR}/../shared/data/real/sksurgery-pivot-1151")
endif()

# Seeded accuracy study of the pivot methods; prints figures.
add_executable(pivot_accuracy pivot_accuracy.cc)
target_link_libraries(pivot_accuracy PRIVATE ciscal_solvers ciscal_sim ciscal_app_main
                      ciscal_warnings)

# The honesty of the claimed uncertainty on a real recording.
add_executable(real_recording real_recording.cc)
target_link_libraries(real_recording PRIVATE ciscal_solvers ciscal_app_main gflags
                      ciscal_warnings)
# Realistic scenarios with the peers.
target_sources(ciscal_bench PRIVATE scenario_sweep.cc)
add_executable(scenarios scenarios.cc)
target_link_libraries(scenarios PRIVATE ciscal_bench ciscal_app_main
                      ciscal_warnings)

# The measurement behind the robust estimator's defaults (branch
# robust); prints figures.
add_executable(robust_choice robust_choice.cc)
target_link_libraries(robust_choice PRIVATE ciscal_solvers ciscal_app_main ciscal_sim gflags
                      ciscal_warnings)

# Scale: cost per frame of the apps at 10^3 ... 10^6 frames.
add_executable(scale_bench scale_bench.cc)
target_link_libraries(scale_bench PRIVATE ciscal_solvers ciscal_app_main ciscal_sim gflags
                      ciscal_warnings)
target_compile_definitions(scale_bench PRIVATE
  CISCAL_PIVOT_APP="$<TARGET_FILE:pivot_app>"
  CISCAL_PA1_APP="$<TARGET_FILE:pa1_app>")
add_dependencies(scale_bench pivot_app pa1_app)

# Multi-pivot recordings: the joint tip against one
# episode's; prints figures.
add_executable(multi_pivot multi_pivot.cc)
target_link_libraries(multi_pivot PRIVATE ciscal_bench ciscal_app_main
                      ciscal_warnings)

# Spin calibration: coverage and error against PLUS's.
target_sources(ciscal_bench PRIVATE spin_sweep.cc)
add_executable(spin_accuracy spin_accuracy.cc)
target_link_libraries(spin_accuracy PRIVATE ciscal_bench ciscal_app_main
                      ciscal_warnings)
