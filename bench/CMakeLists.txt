# The accuracy harness: a library (tested in tests/) and its app.
add_library(ciscal_bench STATIC
  accuracy_sweep.cc
  bench_methods.cc
  distortion_sweep.cc
  registration_sweep.cc
)
target_link_libraries(ciscal_bench
  PUBLIC ciscal_pa1
  PRIVATE ciscal_warnings)
find_package(Threads REQUIRED)
target_link_libraries(ciscal_bench PUBLIC Threads::Threads)

add_executable(accuracy accuracy.cc)
target_link_libraries(accuracy PRIVATE ciscal_bench ciscal_app_main
                      ciscal_warnings)
# Speed benchmarks with Google Benchmark.
if(CISCAL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(speed_bench speed_bench.cc)
  target_link_libraries(speed_bench PRIVATE ciscal_bench ciscal_app_main
                        benchmark::benchmark ciscal_warnings)
  target_compile_definitions(speed_bench PRIVATE
    CISCAL_SYNTH_A_ROOT="${PROJECT_SOURCE_DIR}/data/synth-a")
endif()

# Seeded accuracy study of the pivot methods (issue 3); prints figures.
add_executable(pivot_accuracy pivot_accuracy.cc)
target_link_libraries(pivot_accuracy PRIVATE ciscal_solvers ciscal_app_main
                      ciscal_warnings)
