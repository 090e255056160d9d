find_package(GTest REQUIRED)
include(GoogleTest)

set(CISCAL_DATA_DIR_DEFAULT "${PROJECT_SOURCE_DIR}/../shared/data/pa1")

add_library(ciscal_test_support STATIC test_support.cc)
target_link_libraries(ciscal_test_support
  PUBLIC ciscal_pa1 ciscal_solvers ciscal_sim glog::glog GTest::gtest GTest::gmock
  PRIVATE ciscal_warnings)
target_compile_definitions(ciscal_test_support PRIVATE
  CISCAL_DATA_DIR_DEFAULT="${CISCAL_DATA_DIR_DEFAULT}")

# ciscal_add_test(NAME LABEL label [SOURCES extra.cc...] [LIBS target...]
#                 [PROGRAMS target...] [HEAVY gtest-filter] [TIMEOUT s]
#                 [BENCH])
#
# One GoogleTest executable NAME from NAME.cc and SOURCES, every case a ctest
# test with LABEL, one of:
#   unit         fast checks of one library part
#   statistical  Monte Carlo and coverage checks (seeded)
#   course       the course's data sets (skipped without ../shared)
#   app          runs programs as a user does
#   heavy        the cases matching HEAVY (a gtest filter), instead of LABEL:
#                minutes each under the sanitizers, where the other tests
#                already cover their code paths, so that CI's sanitizer run
#                leaves them out (ctest -LE heavy)
# PROGRAMS are the programs the test runs: each is built first and its path
# is CISCAL_<NAME> (pivot_app: CISCAL_PIVOT_APP). BENCH: needs the bench
# harness (ciscal_bench), built only with CISCAL_BUILD_BENCH. TIMEOUT: of
# each case, in seconds (else ctest's).
function(ciscal_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "BENCH" "LABEL;HEAVY;TIMEOUT"
                        "SOURCES;LIBS;PROGRAMS")
  if(NOT arg_LABEL MATCHES "^(unit|statistical|course|app)$")
    message(FATAL_ERROR "ciscal_add_test(${name}): LABEL must be unit, "
            "statistical, course or app, got '${arg_LABEL}'")
  endif()
  if(arg_BENCH AND NOT CISCAL_BUILD_BENCH)
    return()
  endif()
  add_executable(${name} ${name}.cc ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ciscal_test_support ${arg_LIBS}
                        GTest::gtest_main ciscal_warnings)
  if(arg_BENCH)
    target_link_libraries(${name} PRIVATE ciscal_bench)
  endif()
  target_compile_definitions(${name} PRIVATE
    CISCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CISCAL_POSE_DATA_DIR="${PROJECT_SOURCE_DIR}/data/poses"
    CISCAL_REAL_RECORDING_DEFAULT="${PROJECT_SOURCE_DIR}/../shared/data/real/sksurgery-pivot-1151")
  foreach(program ${arg_PROGRAMS})
    string(TOUPPER "${program}" macro)
    target_compile_definitions(${name} PRIVATE
      CISCAL_${macro}="$<TARGET_FILE:${program}>")
    add_dependencies(${name} ${program})
  endforeach()
  set(properties LABELS ${arg_LABEL})
  if(arg_TIMEOUT)
    list(APPEND properties TIMEOUT ${arg_TIMEOUT})
  endif()
  if(arg_HEAVY)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         TEST_FILTER "-${arg_HEAVY}" PROPERTIES ${properties})
    list(TRANSFORM properties REPLACE "^${arg_LABEL}$" heavy)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         TEST_FILTER "${arg_HEAVY}" PROPERTIES ${properties})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  endif()
endfunction()

# core: types, parsers, readers and writers.
foreach(test point_cloud_test text_reader_test string_util_test pa1_io_test
    json_util_test output_files_test transform_repository_test
    calibration_writers_test point_list_io_test)
  ciscal_add_test(${test} LABEL unit)
endforeach()
ciscal_add_test(pose_io_test LABEL unit)
ciscal_add_test(ndi_tooltracker_csv_test LABEL unit SOURCES ndi_fixture.cc)
ciscal_add_test(pa2_io_test LABEL unit LIBS ciscal_pa2)

# sim: the generators' truth.
foreach(test synthetic_test synthetic_distortion_test)
  ciscal_add_test(${test} LABEL unit)
endforeach()
ciscal_add_test(synthetic_realistic_test LABEL statistical)

# solvers: registration, pivot methods, uncertainty, spin, digitizing.
foreach(test registration_test registration_input_test
    registration_error_theory_test registration_refine_test
    landmark_registration_test pivot_algebraic_test pivot_sphere_test
    pivot_crlb_test pose_quality_test pose_pivot_test robust_loss_test
    bernstein_distortion_test schur_covariance_test marker_conditioning_test
    loss_scale_test recording_hygiene_test pivot_pose_metric_test
    pivot_plus_rule_test spin_axis_test)
  ciscal_add_test(${test} LABEL unit)
endforeach()
ciscal_add_test(pose_spread_test LABEL unit
  HEAVY "PoseSpread.EqualsAllPairsOnRandomAndAdversarialSets")
ciscal_add_test(pivot_robust_test LABEL unit
  HEAVY "RobustPivot.BeatsSksurgeryRansacWith28PercentSlippedFrames")
foreach(test pivot_refine_test distortion_fit_test)
  ciscal_add_test(${test} LABEL statistical)
endforeach()
ciscal_add_test(pose_metric_check_test LABEL statistical
  HEAVY "PoseMetricCheck.DifferenceCovarianceMatchesTheScatterWhereTheModelHolds")
ciscal_add_test(pivot_correlated_covariance_test LABEL statistical
  HEAVY "TrackerErrorCovariance.TotalRegionCoversTheTipOverSessions")
ciscal_add_test(multi_pivot_test LABEL statistical
  HEAVY "MultiPivot.NinetyFivePercentRegionsCover:MultiPivot.JointTipBeatsTheBestSingleEpisode:MultiPivot.EveryEpisodeAndPostIsFound")
ciscal_add_test(multi_pivot_markers_test LABEL statistical
  HEAVY "MultiPivotMarkers.NinetyFivePercentRegionsCover:MultiPivotMarkers.JointTipBeatsTheBestSingleEpisode")

# pa1, pa2, live: the pipelines.
foreach(test pa1_pipeline_test pa1_input_test)
  ciscal_add_test(${test} LABEL unit)
endforeach()
ciscal_add_test(live_pivot_test LABEL unit LIBS ciscal_live)

# The course's data sets and the shared real recording.
foreach(test pa1_course_data_test pivot_course_data_test
    distortion_course_data_test real_recording_test)
  ciscal_add_test(${test} LABEL course)
endforeach()
ciscal_add_test(pa2_course_data_test LABEL course LIBS ciscal_pa2
  HEAVY "Pa2CourseTest.*")

# The programs as a user runs them.
ciscal_add_test(pa1_app_test LABEL app PROGRAMS pa1_app synth_app)
ciscal_add_test(degenerate_geometry_test LABEL app PROGRAMS pa1_app)
ciscal_add_test(determinism_test LABEL app PROGRAMS pa1_app synth_app)
ciscal_add_test(pivot_app_test LABEL app SOURCES ndi_fixture.cc
  PROGRAMS pa1_app synth_app pivot_app compare_app)
ciscal_add_test(hardening_app_test LABEL app
  PROGRAMS pa1_app synth_app pivot_app compare_app synth_poses_app
           synth_landmarks_app)
ciscal_add_test(bad_input_catalogue_test LABEL app
  SOURCES input_catalogue.cc ndi_fixture.cc
  PROGRAMS pa1_app synth_app pivot_app compare_app pa2_app register_app)
ciscal_add_test(pa2_app_test LABEL app LIBS ciscal_pa2
  PROGRAMS pa2_app compare_app
  HEAVY "Pa2AppCourseTest.*:Pa2AppTest.CompareAppTakesPa2Sets:Pa2AppTest.SameSeedSameFiles")
ciscal_add_test(register_app_test LABEL app
  PROGRAMS register_app synth_landmarks_app)
ciscal_add_test(multi_pivot_app_test LABEL app SOURCES ndi_fixture.cc
  PROGRAMS synth_poses_app pivot_app register_app)
ciscal_add_test(spin_app_test LABEL app PROGRAMS pivot_app synth_poses_app)
ciscal_add_test(calibrate_pivot_test LABEL app LIBS ciscal_calib
  PROGRAMS pivot_app)
ciscal_add_test(pivot_report_html_test LABEL unit LIBS ciscal_calib)
if(TARGET pivot_live)
  ciscal_add_test(pivot_live_test LABEL app TIMEOUT 300
    PROGRAMS pivot_live igtl_replay pivot_app synth_poses_app)
endif()

# The benchmark harness (bench/), built with CISCAL_BUILD_BENCH only.
foreach(test accuracy_sweep_test distortion_sweep_test)
  ciscal_add_test(${test} LABEL statistical BENCH)
endforeach()
foreach(test pa2_sweep_test spin_sweep_test)
  ciscal_add_test(${test} LABEL statistical BENCH LIBS ciscal_pa2)
endforeach()
ciscal_add_test(accuracy_app_test LABEL app BENCH
  PROGRAMS accuracy pivot_accuracy)
ciscal_add_test(bench_flags_test LABEL app BENCH
  PROGRAMS accuracy pivot_accuracy real_recording robust_choice scenarios
           scale_bench)
if(CISCAL_BUILD_BENCH)
  # bench/results must match the code: a small committed sweep is rerun and
  # compared byte for byte.
  add_test(NAME bench_results_reproduce
    COMMAND ${CMAKE_COMMAND}
      -DACCURACY=$<TARGET_FILE:accuracy>
      -DEXPECTED=${PROJECT_SOURCE_DIR}/bench/results/accuracy_small.csv
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/accuracy_small.csv
      -P ${CMAKE_CURRENT_SOURCE_DIR}/rerun_sweep.cmake)
  set_tests_properties(bench_results_reproduce PROPERTIES LABELS statistical)
endif()

# Every #include follows the layer table of docs/architecture.md, and the
# check catches a planted upward include.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME include_layers
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
          ${PROJECT_SOURCE_DIR})
add_test(NAME include_layers_self_test
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
          --self-test)
set_tests_properties(include_layers include_layers_self_test
  PROPERTIES LABELS unit)

# pivot_app --report: its refusals, and the shared real recording's page
# as headless Chromium renders it is not blank (skipped without the
# recording or Chromium).
add_test(NAME report_screenshot_test
  COMMAND Python3::Interpreter
          ${CMAKE_CURRENT_SOURCE_DIR}/report_screenshot_test.py
          --pivot_app $<TARGET_FILE:pivot_app>
          --small_recording ${PROJECT_SOURCE_DIR}/data/poses/pivot-matrices.txt
          --recording ${PROJECT_SOURCE_DIR}/../shared/data/real/sksurgery-pivot-1151
          --work_dir ${CMAKE_CURRENT_BINARY_DIR}/report_screenshot)
set_tests_properties(report_screenshot_test PROPERTIES
  LABELS app SKIP_RETURN_CODE 77 TIMEOUT 600)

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
