# Installs the built ciscal into a scratch prefix, then configures, builds
# and runs the consumer project against it.
# Arguments: -DBUILD_DIR=<ciscal build> -DSOURCE_DIR=<this folder> -DWORK_DIR=<scratch>
file(REMOVE_RECURSE "${WORK_DIR}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "failed (${status}): ${ARGN}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix")
# glog is a private dependency: no installed header may include it, and the
# internal headers (which do) are not installed.
file(GLOB_RECURSE headers "${WORK_DIR}/prefix/include/ciscal/*.h")
if(NOT headers)
  message(FATAL_ERROR "no headers installed under include/ciscal")
endif()
foreach(header ${headers})
  if(header MATCHES "_internal\\.h$")
    message(FATAL_ERROR "internal header installed: ${header}")
  endif()
  file(STRINGS "${header}" glog_lines REGEX "#include <glog/")
  if(glog_lines)
    message(FATAL_ERROR "installed header includes glog: ${header}")
  endif()
endforeach()
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/build"
    "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix" -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("${WORK_DIR}/build/consumer")
