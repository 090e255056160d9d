# The PA1 / EM distortion-correction pipeline on the course's file formats.
add_library(ciscal_pa1
  pa1_input.cc
  pa1_pipeline.cc
)
add_library(ciscal::pa1 ALIAS ciscal_pa1)
set_target_properties(ciscal_pa1 PROPERTIES EXPORT_NAME pa1)
target_link_libraries(ciscal_pa1
  PUBLIC ciscal_solvers_pivot ciscal_solvers_distortion
  PRIVATE $<BUILD_INTERFACE:ciscal_warnings>)
