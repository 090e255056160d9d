# The Python module ciscal: the extension _ciscal on the library's entry
# points and the package around it, laid out in the build tree as installed
# (build/python/ciscal/), so that PYTHONPATH=build/python finds it.
pybind11_add_module(_ciscal ciscal_python.cc)
target_link_libraries(_ciscal PRIVATE ciscal_calib ciscal_warnings)
set(ciscal_python_dir ${CMAKE_CURRENT_BINARY_DIR}/ciscal)
set_target_properties(_ciscal PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${ciscal_python_dir})
set(ciscal_python_files __init__.py sksurgery.py)
foreach(file ${ciscal_python_files})
  configure_file(ciscal/${file} ${ciscal_python_dir}/${file} COPYONLY)
endforeach()

# Where Debian's python3 looks: /usr/lib/python3/dist-packages for packages
# of the distribution (prefix /usr), /usr/local/lib/python3.X/dist-packages
# for local installs.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(ciscal_python_install_default lib/python3/dist-packages)
else()
  set(ciscal_python_install_default
      lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(CISCAL_PYTHON_INSTALL_DIR ${ciscal_python_install_default} CACHE STRING
    "Where the ciscal Python package is installed (relative to the prefix)")
install(TARGETS _ciscal LIBRARY DESTINATION ${CISCAL_PYTHON_INSTALL_DIR}/ciscal)
foreach(file ${ciscal_python_files})
  install(FILES ciscal/${file} DESTINATION ${CISCAL_PYTHON_INSTALL_DIR}/ciscal)
endforeach()

if(CISCAL_BUILD_TESTS)
  set(ciscal_python_test_env
      PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}
      CISCAL_DATA_DIR_DEFAULT=${PROJECT_SOURCE_DIR}/../shared/data/pa1)
  foreach(app pivot_app register_app)
    if(TARGET ${app})
      string(TOUPPER ${app} name)
      list(APPEND ciscal_python_test_env CISCAL_${name}=$<TARGET_FILE:${app}>)
    endif()
  endforeach()
  foreach(name module sksurgery bad_input landmarks)
    add_test(NAME python_${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${name}.py)
    set_tests_properties(python_${name} PROPERTIES
      ENVIRONMENT "${ciscal_python_test_env}" LABELS python)
  endforeach()
endif()
