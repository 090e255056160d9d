find_package(GTest REQUIRED)
include(GoogleTest)

set(CISCAL_DATA_DIR_DEFAULT "${PROJECT_SOURCE_DIR}/../shared/data/pa1")

add_library(ciscal_test_support STATIC test_support.cc)
target_link_libraries(ciscal_test_support
  PUBLIC ciscal_pa1 GTest::gtest GTest::gmock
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
    pose_io_test
    pose_quality_test
    pose_pivot_test
    pa1_pipeline_test
    synthetic_test
    pa1_course_data_test
    pa1_app_test
    pivot_app_test
    pivot_crlb_test
    pivot_sphere_test
    registration_error_theory_test
    robust_loss_test
    registration_refine_test
    pivot_refine_test
    pivot_course_data_test
    bernstein_distortion_test
    distortion_fit_test
    distortion_course_data_test
    synthetic_distortion_test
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
    pivot_app_test
    bad_input_catalogue_test
    degenerate_geometry_test
    determinism_test)
  target_compile_definitions(${test} PRIVATE
    CISCAL_PA1_APP="$<TARGET_FILE:pa1_app>"
    CISCAL_SYNTH_APP="$<TARGET_FILE:synth_app>"
    CISCAL_PIVOT_APP="$<TARGET_FILE:pivot_app>"
    CISCAL_COMPARE_APP="$<TARGET_FILE:compare_app>"
    CISCAL_POSE_DATA_DIR="${PROJECT_SOURCE_DIR}/data/poses"
    CISCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${test} pa1_app synth_app pivot_app compare_app)
endforeach()
target_compile_definitions(pose_io_test PRIVATE
  CISCAL_POSE_DATA_DIR="${PROJECT_SOURCE_DIR}/data/poses")

# A consumer built without the sanitizer flags cannot link instrumented
# libraries, so the sanitizer build leaves this test out.
if(NOT CISCAL_SANITIZE)
  add_test(NAME find_package_consumer
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/find_package
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/find_package_consumer
      -P ${CMAKE_CURRENT_SOURCE_DIR}/find_package/run.cmake)
endif()

# Tests of the accuracy harness (bench/); left out of the lean sanitizer
# build, which sets CISCAL_BUILD_BENCH=OFF.
if(CISCAL_BUILD_BENCH)
  foreach(test accuracy_sweep_test accuracy_app_test distortion_sweep_test)
    add_executable(${test} ${test}.cc)
    target_link_libraries(${test} PRIVATE ciscal_test_support ciscal_bench
                          GTest::gtest_main ciscal_warnings)
    gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60)
  endforeach()
  target_compile_definitions(accuracy_app_test PRIVATE
    CISCAL_ACCURACY_APP="$<TARGET_FILE:accuracy>")
  add_dependencies(accuracy_app_test accuracy)
endif()

# PA2 (issue 14): readers, pipeline and error budget on the course's sets,
# and pa2_app as a user runs it.
foreach(test pa2_io_test pa2_course_data_test pa2_app_test)
  add_executable(${test} ${test}.cc)
  target_link_libraries(${test} PRIVATE ciscal_test_support ciscal_pa2
                        GTest::gtest_main ciscal_warnings)
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60)
endforeach()
target_compile_definitions(pa2_app_test PRIVATE
  CISCAL_PA2_APP="$<TARGET_FILE:pa2_app>"
  CISCAL_COMPARE_APP="$<TARGET_FILE:compare_app>")
add_dependencies(pa2_app_test pa2_app compare_app)
# The bad-input catalogue covers pa2_app and the PA2 readers.
target_compile_definitions(bad_input_catalogue_test PRIVATE
  CISCAL_PA2_APP="$<TARGET_FILE:pa2_app>")
add_dependencies(bad_input_catalogue_test pa2_app)

# structure-b (issue 10): every bench program goes through AppMain; the app
# test checks pivot_accuracy's exit status too.
if(CISCAL_BUILD_BENCH)
  target_compile_definitions(accuracy_app_test PRIVATE
    CISCAL_PIVOT_ACCURACY_APP="$<TARGET_FILE:pivot_accuracy>")
  add_dependencies(accuracy_app_test pivot_accuracy)
endif()
