# Benchmarks are added by the benchmark issue.

# Seeded accuracy study of the pivot methods (issue 3); prints figures.
add_executable(pivot_accuracy pivot_accuracy.cc)
target_link_libraries(pivot_accuracy PRIVATE ciscal_solvers gflags
                      ciscal_warnings)
