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
    pivot_algebraic_test
    pa1_pipeline_test
    synthetic_test
    pa1_course_data_test
    pa1_app_test
    bad_input_catalogue_test
    degenerate_geometry_test
    determinism_test)
  add_executable(${test} ${test}.cc)
  target_link_libraries(${test} PRIVATE ciscal_test_support GTest::gtest_main
                        ciscal_warnings)
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60)
endforeach()

target_sources(bad_input_catalogue_test PRIVATE input_catalogue.cc)

# Tests that run the apps as a user does.
foreach(test
    pa1_app_test
    bad_input_catalogue_test
    degenerate_geometry_test
    determinism_test)
  target_compile_definitions(${test} PRIVATE
    CISCAL_PA1_APP="$<TARGET_FILE:pa1_app>"
    CISCAL_SYNTH_APP="$<TARGET_FILE:synth_app>"
    CISCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${test} pa1_app synth_app)
endforeach()
