add_library(ciscal_app_main STATIC app_main.cc course_report.cc)
target_link_libraries(ciscal_app_main
  PUBLIC ciscal_core gflags
  PRIVATE glog::glog ciscal_warnings)
# --version prints the project's version; --help lists the flags defined in
# the project's sources.
target_compile_definitions(ciscal_app_main PRIVATE
  CISCAL_VERSION="${PROJECT_VERSION}"
  CISCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The flags the pivot calibration programs share (apps/pivot_flags.h): a
# static library, so that each program links the groups it uses only.
add_library(ciscal_pivot_flags STATIC calibration_flags.cc method_flags.cc
            recording_flags.cc output_flags.cc)
target_link_libraries(ciscal_pivot_flags
  PUBLIC ciscal_app_main ciscal_calib
  PRIVATE ciscal_warnings)

foreach(app pa1_app synth_app synth_poses_app)
  add_executable(${app} ${app}.cc)
  target_link_libraries(${app} PRIVATE ciscal_app_main ciscal_pa1
                        ciscal_warnings)
  install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
target_link_libraries(synth_app PRIVATE ciscal_sim)
target_link_libraries(synth_poses_app PRIVATE ciscal_sim)

foreach(app pivot_app compare_app)
  add_executable(${app} ${app}.cc)
  target_link_libraries(${app} PRIVATE ciscal_pivot_flags ciscal_warnings)
  install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

# pa2_app, and compare_app takes PA2 sets too.
add_library(ciscal_pa2_cli STATIC pa2_compare.cc pa2_report.cc)
target_link_libraries(ciscal_pa2_cli
  PUBLIC ciscal_app_main ciscal_pa2
  PRIVATE ciscal_warnings)
target_link_libraries(compare_app PRIVATE ciscal_pa2_cli)

add_executable(pa2_app pa2_app.cc)
target_link_libraries(pa2_app PRIVATE ciscal_pivot_flags ciscal_pa2_cli
                      ciscal_warnings)
install(TARGETS pa2_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Live calibration over OpenIGTLink: pivot_live and its replay
# server igtl_replay, built only when the OpenIGTLink library is installed
# (Debian: libopenigtlink-dev).
find_package(OpenIGTLink QUIET)
if(OpenIGTLink_FOUND)
  find_package(Threads REQUIRED)
  # The package's UseOpenIGTLink.cmake changes global flags; an imported
  # target keeps its headers and library to the two programs.
  find_library(ciscal_openigtlink_library NAMES ${OpenIGTLink_LIBRARIES}
               HINTS ${OpenIGTLink_LIBRARY_DIRS})
  add_library(ciscal_openigtlink INTERFACE)
  target_include_directories(ciscal_openigtlink SYSTEM INTERFACE
                             ${OpenIGTLink_INCLUDE_DIRS})
  target_link_libraries(ciscal_openigtlink INTERFACE
                        ${ciscal_openigtlink_library} Threads::Threads)
  add_library(ciscal_igtl_cli STATIC igtl_transport.cc)
  target_link_libraries(ciscal_igtl_cli
    PUBLIC ciscal_core ciscal_openigtlink
    PRIVATE ciscal_warnings)
  add_executable(pivot_live pivot_live.cc)
  target_link_libraries(pivot_live PRIVATE ciscal_pivot_flags ciscal_live
                        ciscal_igtl_cli ciscal_warnings)
  add_executable(igtl_replay igtl_replay.cc)
  target_link_libraries(igtl_replay PRIVATE ciscal_app_main ciscal_igtl_cli
                        ciscal_warnings)
  install(TARGETS pivot_live igtl_replay
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "OpenIGTLink not found: pivot_live and igtl_replay are not "
          "built (install libopenigtlink-dev to build them)")
endif()
# Point registration: register_app.
add_executable(register_app register_app.cc)
target_link_libraries(register_app PRIVATE ciscal_app_main ciscal_calib
                      ciscal_warnings)
install(TARGETS register_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_executable(synth_landmarks_app synth_landmarks_app.cc)
target_link_libraries(synth_landmarks_app PRIVATE ciscal_app_main ciscal_sim
                      ciscal_warnings)
