cmake_minimum_required(VERSION 3.16)
project(ciscal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The static libraries also link into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests, apps and benchmarks by default only when ciscal is the top-level
# project, not when another project adds it with add_subdirectory.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(ciscal_top_level ON)
else()
  set(ciscal_top_level OFF)
endif()
option(CISCAL_BUILD_TESTS "Build the GoogleTest suite" ${ciscal_top_level})
option(CISCAL_BUILD_APPS "Build the command-line programs" ${ciscal_top_level})
option(CISCAL_BUILD_BENCH
       "Build the speed benchmarks (Google Benchmark; skipped if missing)"
       ${ciscal_top_level})
option(CISCAL_SANITIZE
       "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer"
       OFF)
option(CISCAL_BUILD_FUZZ
       "Build the libFuzzer targets in fuzz/ (clang; implies CISCAL_SANITIZE)"
       OFF)

# The Python module (python/): on by default when pybind11 and Python 3 are
# found, except in the sanitizer builds (an instrumented module would need
# the sanitizer runtime preloaded into the interpreter).
if(NOT CISCAL_SANITIZE AND NOT CISCAL_BUILD_FUZZ)
  # Debian's interpreter: the one python3-numpy and python3-pybind11 are
  # built for; a pyenv or venv python3 earlier on PATH lacks them.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(ciscal_python_default ON)
else()
  set(ciscal_python_default OFF)
endif()
option(CISCAL_BUILD_PYTHON
       "Build the Python module ciscal (pybind11; off when it is missing)"
       ${ciscal_python_default})

include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.0 REQUIRED)
find_package(gflags REQUIRED)
find_package(glog REQUIRED)

# Warnings for the project's own targets only.
add_library(ciscal_warnings INTERFACE)
target_compile_options(ciscal_warnings INTERFACE -Wall -Wextra)

# Set before any target so that the libraries, apps, tests and fuzzers are
# all instrumented alike. Any sanitizer report aborts, so a test fails on it.
if(CISCAL_SANITIZE OR CISCAL_BUILD_FUZZ)
  set(ciscal_sanitize_flags -fsanitize=address,undefined
      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${ciscal_sanitize_flags} -g)
  add_link_options(${ciscal_sanitize_flags})
  # Under ASan, Eigen stops trusting malloc's alignment and frees through its
  # own aligned allocator, while the uninstrumented Ceres library allocates
  # Eigen matrices (e.g. covariances) with plain malloc: freeing those is a
  # mismatch that ASan reports. glibc's and ASan's malloc both align to 16,
  # so keep Eigen on plain malloc, as Ceres was built.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(CISCAL_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CISCAL_BUILD_FUZZ needs clang (libFuzzer), e.g. "
            "-DCMAKE_CXX_COMPILER=clang++-14; this is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The library's layers live under ciscal/<layer>/ and are included as
# "ciscal/<layer>/x.h" from the source root, in the tree as once installed.
set(ciscal_layers core sim solvers pa1 pa2 live calib)
foreach(layer ${ciscal_layers})
  add_subdirectory(ciscal/${layer})
endforeach()
# The tests run the apps, so they bring them in; the harness's tests are
# built only with CISCAL_BUILD_BENCH (the sanitizer build leaves both out).
if(CISCAL_BUILD_APPS OR CISCAL_BUILD_TESTS OR CISCAL_BUILD_BENCH)
  add_subdirectory(apps)
endif()
if(CISCAL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CISCAL_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

if(CISCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CISCAL_BUILD_PYTHON)
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "CISCAL_BUILD_PYTHON needs Python 3 and pybind11 "
            "(pybind11-dev, python3-dev), and no sanitizer build")
  endif()
  if(CISCAL_BUILD_TESTS)
    enable_testing()
  endif()
  add_subdirectory(python)
endif()

# Install and export so that find_package(ciscal) works.
include(CMakePackageConfigHelpers)
install(TARGETS ciscal_core ciscal_sim ciscal_solvers ${ciscal_solvers_folders}
                ciscal_pa1 ciscal_pa2 ciscal_live ciscal_calib
        EXPORT ciscalTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ciscal/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ciscal
        FILES_MATCHING PATTERN "*.h"
        PATTERN "*_internal.h" EXCLUDE)
install(EXPORT ciscalTargets NAMESPACE ciscal::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ciscal)
configure_package_config_file(cmake/ciscalConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ciscalConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ciscal)
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/ciscalConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ciscalConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/ciscalConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ciscal)
