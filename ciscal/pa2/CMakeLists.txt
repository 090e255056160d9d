# The PA2 pipeline: EM distortion correction on many frames,
# fiducial registration EM -> CT, navigation, and its error budget.
add_library(ciscal_pa2
  pa2_error_budget.cc
  pa2_pipeline.cc
)
add_library(ciscal::pa2 ALIAS ciscal_pa2)
set_target_properties(ciscal_pa2 PROPERTIES EXPORT_NAME pa2)
target_link_libraries(ciscal_pa2
  PUBLIC ciscal_pa1 ciscal_solvers
  PRIVATE ciscal_sim
  PRIVATE $<BUILD_INTERFACE:ciscal_warnings>)
