add_library(ciscal_core
  calibration_writers.cc
  course_io.cc
  file_util.cc
  json_util.cc
  ndi_tooltracker_csv.cc
  output_files.cc
  pa1_io.cc
  pa2_io.cc
  point_cloud.cc
  pose_io.cc
  pose_io_internal.cc
  string_util.cc
  text_reader.cc
  transform_repository.cc
)
add_library(ciscal::core ALIAS ciscal_core)
set_target_properties(ciscal_core PROPERTIES EXPORT_NAME core)
# Headers are included as "ciscal/<layer>/x.h" from the source root, in the
# tree as once installed. Every layer links core, so every target gets it.
target_include_directories(ciscal_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ciscal_core PUBLIC cxx_std_17)
target_link_libraries(ciscal_core
  PUBLIC Eigen3::Eigen
  PRIVATE glog::glog $<BUILD_INTERFACE:ciscal_warnings>)

# Point registration: landmark-list readers.
target_sources(ciscal_core PRIVATE json_reader.cc point_list_io.cc)
