add_library(ciscal_app_main STATIC app_main.cc)
target_link_libraries(ciscal_app_main
  PUBLIC ciscal_core gflags
  PRIVATE ciscal_warnings)

foreach(app pa1_app synth_app synth_poses_app)
  add_executable(${app} ${app}.cc)
  target_link_libraries(${app} PRIVATE ciscal_app_main ciscal_solvers
                        ciscal_warnings)
  install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
