# The calibration use cases on top of the solvers: reading a recording of
# any format, the one calibration call with the product's defaults, its
# reports and output files.
add_library(ciscal_calib
  calibration_output.cc
  digitization_report.cc
  landmark_options.cc
  pivot_calibration.cc
  pivot_recording.cc
  pivot_report.cc
  pivot_report_html.cc
  spin_calibration.cc
)
add_library(ciscal::calib ALIAS ciscal_calib)
set_target_properties(ciscal_calib PROPERTIES EXPORT_NAME calib)
target_link_libraries(ciscal_calib
  PUBLIC ciscal_pa1 ciscal_solvers
  PRIVATE $<BUILD_INTERFACE:ciscal_warnings>)
