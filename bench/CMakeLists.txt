# The accuracy harness: a library (tested in tests/) and its app.
add_library(ciscal_bench STATIC
  accuracy_sweep.cc
  bench_methods.cc
)
target_link_libraries(ciscal_bench
  PUBLIC ciscal_solvers
  PRIVATE ciscal_warnings)
find_package(Threads REQUIRED)
target_link_libraries(ciscal_bench PUBLIC Threads::Threads)

add_executable(accuracy accuracy.cc)
target_link_libraries(accuracy PRIVATE ciscal_bench ciscal_app_main
                      ciscal_warnings)
