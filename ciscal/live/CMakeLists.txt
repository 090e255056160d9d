# Live calibration: the protocol-independent part of pivot_live
# (transform composition, gating, re-estimation schedule, stopping rule).
add_library(ciscal_live
  live_pivot.cc
  transform_composer.cc
)
add_library(ciscal::live ALIAS ciscal_live)
set_target_properties(ciscal_live PROPERTIES EXPORT_NAME live)
target_link_libraries(ciscal_live
  PUBLIC ciscal_solvers
  PRIVATE $<BUILD_INTERFACE:ciscal_warnings>)
