find_package(GTest REQUIRED)
include(GoogleTest)

set(CISCAL_DATA_DIR_DEFAULT "${PROJECT_SOURCE_DIR}/../shared/data/pa1")

add_library(ciscal_test_support STATIC test_support.cc)
target_link_libraries(ciscal_test_support
  PUBLIC ciscal_solvers GTest::gtest GTest::gmock
  PRIVATE ciscal_warnings)
target_compile_definitions(ciscal_test_support PRIVATE
  CISCAL_DATA_DIR_DEFAULT="${CISCAL_DATA_DIR_DEFAULT}")

foreach(test
    point_cloud_test
    text_reader_test
    pa1_io_test
    registration_test
    registration_input_test
    pivot_algebraic_test
    pa1_pipeline_test
    synthetic_test
    pa1_course_data_test
    pa1_app_test
    pivot_crlb_test
    pivot_sphere_test
    registration_error_theory_test
    accuracy_sweep_test
    accuracy_app_test
    robust_loss_test
    registration_refine_test
    pivot_refine_test
    pivot_course_data_test)
  add_executable(${test} ${test}.cc)
  target_link_libraries(${test} PRIVATE ciscal_test_support GTest::gtest_main
                        ciscal_warnings)
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60)
endforeach()

target_compile_definitions(pa1_app_test PRIVATE
  CISCAL_PA1_APP="$<TARGET_FILE:pa1_app>"
  CISCAL_SYNTH_APP="$<TARGET_FILE:synth_app>")
add_dependencies(pa1_app_test pa1_app synth_app)
target_link_libraries(accuracy_sweep_test PRIVATE ciscal_bench)
target_compile_definitions(accuracy_app_test PRIVATE
  CISCAL_ACCURACY_APP="$<TARGET_FILE:accuracy>")
add_dependencies(accuracy_app_test accuracy)
