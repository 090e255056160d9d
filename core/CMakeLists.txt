add_library(ciscal_core
  course_io.cc
  pa1_io.cc
  pa2_io.cc
  pose_io.cc
  point_cloud.cc
  synthetic.cc
  synthetic_distortion.cc
  synthetic_pa2.cc
  text_reader.cc
)
add_library(ciscal::core ALIAS ciscal_core)
set_target_properties(ciscal_core PROPERTIES EXPORT_NAME core)
target_include_directories(ciscal_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ciscal>)
target_link_libraries(ciscal_core
  PUBLIC Eigen3::Eigen glog::glog
  PRIVATE $<BUILD_INTERFACE:ciscal_warnings>)
