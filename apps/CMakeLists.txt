add_library(ciscal_app_main STATIC app_main.cc course_report.cc report_text.cc)
target_link_libraries(ciscal_app_main
  PUBLIC ciscal_core gflags
  PRIVATE ciscal_warnings)

# Flags and reports shared by the pivot calibration apps.
add_library(ciscal_pivot_cli STATIC pivot_input.cc pivot_report.cc)
target_link_libraries(ciscal_pivot_cli
  PUBLIC ciscal_app_main ciscal_pa1
  PRIVATE ciscal_warnings)

foreach(app pa1_app synth_app synth_poses_app)
  add_executable(${app} ${app}.cc)
  target_link_libraries(${app} PRIVATE ciscal_app_main ciscal_pa1
                        ciscal_warnings)
  install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

foreach(app pivot_app compare_app)
  add_executable(${app} ${app}.cc)
  target_link_libraries(${app} PRIVATE ciscal_pivot_cli ciscal_warnings)
  install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
# PA2 (issue 14): pa2_app, and compare_app takes PA2 sets too.
add_library(ciscal_pa2_cli STATIC pa2_compare.cc pa2_report.cc)
target_link_libraries(ciscal_pa2_cli
  PUBLIC ciscal_app_main ciscal_pa2
  PRIVATE ciscal_warnings)
target_link_libraries(compare_app PRIVATE ciscal_pa2_cli)

add_executable(pa2_app pa2_app.cc)
target_link_libraries(pa2_app PRIVATE ciscal_pivot_cli ciscal_pa2_cli
                      ciscal_warnings)
install(TARGETS pa2_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
