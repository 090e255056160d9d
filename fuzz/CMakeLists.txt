# One libFuzzer target per course reader (PA1, PA2), all built from
# reader_fuzzer.cc, and one for the whole PA1 computation.
foreach(kind CalBody CalReadings EmPivot OptPivot Output1 Auxiliary
        CtFiducials EmFiducials EmNav Output2 Auxiliary2)
  string(TOLOWER ${kind} name)
  add_executable(fuzz_${name} reader_fuzzer.cc)
  target_compile_definitions(fuzz_${name} PRIVATE CISCAL_FUZZ_KIND=${kind})
  target_link_libraries(fuzz_${name} PRIVATE ciscal_core glog::glog ciscal_warnings)
  list(APPEND ciscal_fuzzers fuzz_${name})
endforeach()
add_executable(fuzz_pipeline pipeline_fuzzer.cc)
target_compile_definitions(fuzz_pipeline PRIVATE
  CISCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fuzz_pipeline PRIVATE ciscal_pa1 glog::glog ciscal_warnings)
list(APPEND ciscal_fuzzers fuzz_pipeline)

foreach(fuzzer ${ciscal_fuzzers})
  target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzzers DEPENDS ${ciscal_fuzzers})

# Exports: one target per pose reader, built from
# pose_reader_fuzzer.cc, and one for NDI ToolTracker's CSV.
foreach(format Matrices Plus Csv Ndi)
  string(TOLOWER ${format} name)
  add_executable(fuzz_pose_${name} pose_reader_fuzzer.cc)
  target_compile_definitions(fuzz_pose_${name} PRIVATE
    CISCAL_FUZZ_POSE_FORMAT=${format})
  target_link_libraries(fuzz_pose_${name} PRIVATE ciscal_core ciscal_warnings)
  target_link_options(fuzz_pose_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers fuzz_pose_${name})
endforeach()

# Point registration: one target per landmark-list format.
foreach(format Csv Fcsv MarkupsJson PostsJson)
  string(TOLOWER ${format} name)
  add_executable(fuzz_points_${name} point_list_fuzzer.cc)
  target_compile_definitions(fuzz_points_${name} PRIVATE
    CISCAL_FUZZ_POINT_FORMAT=${format})
  target_link_libraries(fuzz_points_${name} PRIVATE ciscal_core glog::glog
                        ciscal_warnings)
  target_link_options(fuzz_points_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers fuzz_points_${name})
endforeach()
