find_package(GTest REQUIRED)
include(GoogleTest)

set(CISCAL_DATA_DIR_DEFAULT "${PROJECT_SOURCE_DIR}/../shared/data/pa1")

add_library(ciscal_test_support STATIC test_support.cc)
target_link_libraries(ciscal_test_support
  PUBLIC ciscal_pa1 ciscal_sim glog::glog GTest::gtest GTest::gmock
  PRIVATE ciscal_warnings)
target_compile_definitions(ciscal_test_support PRIVATE
  CISCAL_DATA_DIR_DEFAULT="${CISCAL_DATA_DIR_DEFAULT}")

# Exports (issue 12, issue 15 items 4, 6, 7): tracker export readers, PLUS
# transform chains, calibration writers.
set(ciscal_exports_tests
    ndi_tooltracker_csv_test
    transform_repository_test
    calibration_writers_test)

# structure-a (issue 10): ctest labels, so that `ctest -L unit` runs the fast
# tests alone; a test executable not listed here is a unit test.
set(ciscal_statistical_tests pivot_refine_test distortion_fit_test
    accuracy_sweep_test distortion_sweep_test)
set(ciscal_course_tests pa1_course_data_test pivot_course_data_test
    distortion_course_data_test)
set(ciscal_app_tests pa1_app_test pivot_app_test bad_input_catalogue_test
    degenerate_geometry_test determinism_test accuracy_app_test)
function(ciscal_test_label test out)
  set(label unit)
  foreach(kind statistical course app)
    if(test IN_LIST ciscal_${kind}_tests)
      set(label ${kind})
    endif()
  endforeach()
  set(${out} ${label} PARENT_SCOPE)
endfunction()
# Hardening II (issue 15).
set(CISCAL_HARDENING_TESTS
    pose_spread_test
    schur_covariance_test
    marker_conditioning_test
    json_util_test
    output_files_test
    pa1_input_test
    hardening_app_test)

foreach(test
    ${ciscal_exports_tests}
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
    determinism_test
    ${CISCAL_HARDENING_TESTS})
  add_executable(${test} ${test}.cc)
  target_link_libraries(${test} PRIVATE ciscal_test_support GTest::gtest_main
                        ciscal_warnings)
  ciscal_test_label(${test} label)
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endforeach()

target_sources(bad_input_catalogue_test PRIVATE input_catalogue.cc)

# Robust pivot calibration (issue 11, branch robust).
foreach(test loss_scale_test pivot_robust_test recording_hygiene_test)
  add_executable(${test} ${test}.cc)
  target_link_libraries(${test} PRIVATE ciscal_test_support GTest::gtest_main
                        ciscal_warnings)
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60)
endforeach()

# The pose model weighted in the tool frame (issue 11, branch robust2).
add_executable(pivot_pose_metric_test pivot_pose_metric_test.cc)
target_link_libraries(pivot_pose_metric_test PRIVATE ciscal_test_support
                      GTest::gtest_main ciscal_warnings)
gtest_discover_tests(pivot_pose_metric_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS unit)
# Its check against the isotropic model (Hausman's test, session 4).
add_executable(pose_metric_check_test pose_metric_check_test.cc)
target_link_libraries(pose_metric_check_test PRIVATE ciscal_test_support
                      GTest::gtest_main ciscal_warnings)
gtest_discover_tests(pose_metric_check_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS statistical)

# Tests that run the apps as a user does.
foreach(test
    pa1_app_test
    pivot_app_test
    bad_input_catalogue_test
    degenerate_geometry_test
    determinism_test
    hardening_app_test)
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
# Hardening II: the app tests also run synth_poses_app.
target_compile_definitions(hardening_app_test PRIVATE
  CISCAL_SYNTH_POSES_APP="$<TARGET_FILE:synth_poses_app>")
add_dependencies(hardening_app_test synth_poses_app)

# Issue 10: the installed layers are included as "ciscal/<layer>/x.h".
add_test(NAME include_prefix
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/include_prefix.cmake)
set_tests_properties(include_prefix PROPERTIES LABELS unit)

# A consumer built without the sanitizer flags cannot link instrumented
# libraries, so the sanitizer build leaves this test out.
if(NOT CISCAL_SANITIZE AND NOT CISCAL_BUILD_FUZZ)
  add_test(NAME find_package_consumer
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/find_package
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/find_package_consumer
      -P ${CMAKE_CURRENT_SOURCE_DIR}/find_package/run.cmake)
  set_tests_properties(find_package_consumer PROPERTIES LABELS install)
endif()

# Tests of the accuracy harness (bench/); left out of the lean sanitizer
# build, which sets CISCAL_BUILD_BENCH=OFF.
if(CISCAL_BUILD_BENCH)
  foreach(test accuracy_sweep_test accuracy_app_test distortion_sweep_test)
    add_executable(${test} ${test}.cc)
    target_link_libraries(${test} PRIVATE ciscal_test_support ciscal_bench
                          GTest::gtest_main ciscal_warnings)
    ciscal_test_label(${test} label)
    gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${label})
  endforeach()
  target_compile_definitions(accuracy_app_test PRIVATE
    CISCAL_ACCURACY_APP="$<TARGET_FILE:accuracy>")
  add_dependencies(accuracy_app_test accuracy)
endif()

# Uncertainty under time-correlated and tracker error (issue 11, items 4,
# 5, 8), and the honesty goal on the shared real recording.
foreach(test pivot_correlated_covariance_test real_recording_test
    synthetic_realistic_test)
  add_executable(${test} ${test}.cc)
  target_link_libraries(${test} PRIVATE ciscal_test_support GTest::gtest_main
                        ciscal_warnings)
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60)
endforeach()
target_compile_definitions(real_recording_test PRIVATE
  CISCAL_REAL_RECORDING_DEFAULT="${PROJECT_SOURCE_DIR}/../shared/data/real/sksurgery-pivot-1151")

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

# structure-b (issue 10): the PLUS rule, a method added through the registry.
add_executable(pivot_plus_rule_test pivot_plus_rule_test.cc)
target_link_libraries(pivot_plus_rule_test PRIVATE ciscal_test_support
                      GTest::gtest_main ciscal_warnings)
gtest_discover_tests(pivot_plus_rule_test DISCOVERY_TIMEOUT 60)

# structure-b (issue 10): bench/results must match the code; a small
# committed sweep is rerun and compared byte for byte.
if(CISCAL_BUILD_BENCH)
  add_test(NAME bench_results_reproduce
    COMMAND ${CMAKE_COMMAND}
      -DACCURACY=$<TARGET_FILE:accuracy>
      -DEXPECTED=${PROJECT_SOURCE_DIR}/bench/results/accuracy_small.csv
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/accuracy_small.csv
      -P ${CMAKE_CURRENT_SOURCE_DIR}/rerun_sweep.cmake)
  set_tests_properties(bench_results_reproduce PROPERTIES LABELS statistical)
endif()

# Exports: files in NDI ToolTracker's layout, for its reader's tests and the
# bad-input catalogue.
target_sources(ndi_tooltracker_csv_test PRIVATE ndi_fixture.cc)
target_sources(bad_input_catalogue_test PRIVATE ndi_fixture.cc)
target_sources(pivot_app_test PRIVATE ndi_fixture.cc)

# structure-a (issue 10): the string helpers of core/string_util.h.
foreach(test string_util_test)
  add_executable(${test} ${test}.cc)
  target_link_libraries(${test} PRIVATE ciscal_test_support GTest::gtest_main
                        ciscal_warnings)
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()

# Live calibration (issue 16): live/ without sockets; pivot_live against
# igtl_replay on loopback when OpenIGTLink is installed.
foreach(test live_pivot_test)
  add_executable(${test} ${test}.cc)
  target_link_libraries(${test} PRIVATE ciscal_test_support ciscal_live
                        GTest::gtest_main ciscal_warnings)
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()
if(TARGET pivot_live)
  add_executable(pivot_live_test pivot_live_test.cc)
  target_link_libraries(pivot_live_test PRIVATE ciscal_test_support
                        GTest::gtest_main ciscal_warnings)
  target_compile_definitions(pivot_live_test PRIVATE
    CISCAL_PIVOT_LIVE="$<TARGET_FILE:pivot_live>"
    CISCAL_IGTL_REPLAY="$<TARGET_FILE:igtl_replay>"
    CISCAL_PIVOT_APP="$<TARGET_FILE:pivot_app>"
    CISCAL_SYNTH_POSES_APP="$<TARGET_FILE:synth_poses_app>")
  add_dependencies(pivot_live_test pivot_live igtl_replay pivot_app
                   synth_poses_app)
  gtest_discover_tests(pivot_live_test DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS app TIMEOUT 300)
endif()
# hard2 (issue 15, item 13): every benchmark program validates its flags.
if(CISCAL_BUILD_BENCH)
  add_executable(bench_flags_test bench_flags_test.cc)
  target_link_libraries(bench_flags_test PRIVATE ciscal_test_support
                        GTest::gtest_main ciscal_warnings)
  target_compile_definitions(bench_flags_test PRIVATE
    CISCAL_ACCURACY_APP="$<TARGET_FILE:accuracy>"
    CISCAL_PIVOT_ACCURACY_APP="$<TARGET_FILE:pivot_accuracy>"
    CISCAL_REAL_RECORDING_APP="$<TARGET_FILE:real_recording>"
    CISCAL_ROBUST_CHOICE_APP="$<TARGET_FILE:robust_choice>"
    CISCAL_SCENARIOS_APP="$<TARGET_FILE:scenarios>"
    CISCAL_SCALE_BENCH_APP="$<TARGET_FILE:scale_bench>")
  add_dependencies(bench_flags_test accuracy pivot_accuracy real_recording
                   robust_choice scenarios scale_bench)
  gtest_discover_tests(bench_flags_test DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS app)
endif()
# Point registration (issue 13, register_app): landmark readers, the
# registration pipeline and its error predictions, the app as a user runs it.
foreach(test point_list_io_test landmark_registration_test register_app_test)
  add_executable(${test} ${test}.cc)
  target_link_libraries(${test} PRIVATE ciscal_test_support GTest::gtest_main
                        ciscal_warnings)
  set(label unit)
  if(test STREQUAL register_app_test)
    set(label app)
  endif()
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endforeach()
target_compile_definitions(register_app_test PRIVATE
  CISCAL_REGISTER_APP="$<TARGET_FILE:register_app>"
  CISCAL_SYNTH_LANDMARKS_APP="$<TARGET_FILE:synth_landmarks_app>")
add_dependencies(register_app_test register_app synth_landmarks_app)
# The bad-input catalogue covers the landmark CSV reader and register_app.
target_compile_definitions(bad_input_catalogue_test PRIVATE
  CISCAL_REGISTER_APP="$<TARGET_FILE:register_app>")
add_dependencies(bad_input_catalogue_test register_app)
# PA2 benchmark (issue 14, branch pa2x): the PA2 sweep of bench/pa2_sweep.h.
if(CISCAL_BUILD_BENCH)
  add_executable(pa2_sweep_test pa2_sweep_test.cc)
  target_link_libraries(pa2_sweep_test PRIVATE ciscal_test_support ciscal_bench
                        GTest::gtest_main ciscal_warnings)
  gtest_discover_tests(pa2_sweep_test DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS statistical)
endif()
# Multi-pivot recordings (issue 13 part 1, branch multipivot): episodes, the
# joint tip and posts, their coverage.
add_executable(multi_pivot_test multi_pivot_test.cc)
target_link_libraries(multi_pivot_test PRIVATE ciscal_test_support
                      GTest::gtest_main ciscal_warnings)
gtest_discover_tests(multi_pivot_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS statistical)
add_executable(multi_pivot_app_test multi_pivot_app_test.cc ndi_fixture.cc)
target_link_libraries(multi_pivot_app_test PRIVATE ciscal_test_support
                      GTest::gtest_main ciscal_warnings)
target_compile_definitions(multi_pivot_app_test PRIVATE
  CISCAL_SYNTH_POSES_APP="$<TARGET_FILE:synth_poses_app>"
  CISCAL_PIVOT_APP="$<TARGET_FILE:pivot_app>"
  CISCAL_REGISTER_APP="$<TARGET_FILE:register_app>"
  CISCAL_POSE_DATA_DIR="${PROJECT_SOURCE_DIR}/data/poses")
add_dependencies(multi_pivot_app_test synth_poses_app pivot_app register_app)
gtest_discover_tests(multi_pivot_app_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS app)

# Spin calibration (issue 13 part 3, branch spin): the axis estimators and
# the tool-tip frame; the coverage of their 95% regions (bench/spin_sweep).
add_executable(spin_axis_test spin_axis_test.cc)
target_link_libraries(spin_axis_test PRIVATE ciscal_test_support
                      GTest::gtest_main ciscal_warnings)
gtest_discover_tests(spin_axis_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS unit)
if(CISCAL_BUILD_BENCH)
  add_executable(spin_sweep_test spin_sweep_test.cc)
  target_link_libraries(spin_sweep_test PRIVATE ciscal_test_support
                        ciscal_bench GTest::gtest_main ciscal_warnings)
  gtest_discover_tests(spin_sweep_test DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS statistical)
endif()
add_executable(spin_app_test spin_app_test.cc)
target_link_libraries(spin_app_test PRIVATE ciscal_test_support
                      GTest::gtest_main ciscal_warnings)
gtest_discover_tests(spin_app_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)
target_compile_definitions(spin_app_test PRIVATE
  CISCAL_PIVOT_APP="$<TARGET_FILE:pivot_app>"
  CISCAL_SYNTH_POSES_APP="$<TARGET_FILE:synth_poses_app>"
  CISCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(spin_app_test pivot_app synth_poses_app)

# The multi-pivot marker model (issue 13 part 1, branch multimarker): the
# joint tip and posts from the raw markers, their coverage.
add_executable(multi_pivot_markers_test multi_pivot_markers_test.cc)
target_link_libraries(multi_pivot_markers_test PRIVATE ciscal_test_support
                      GTest::gtest_main ciscal_warnings)
gtest_discover_tests(multi_pivot_markers_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS statistical)
