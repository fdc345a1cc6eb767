# SPDX-License-Identifier: MIT
# The Python module (docs/python.md): the ltsg package (python/ltsg/*.py) and its extension
# ltsg._core, assembled in <build>/python/ltsg so that PYTHONPATH=<build>/python imports it, and
# installed to LTSG_PYTHON_INSTALL_DIR.
# NO_EXTRAS: no LTO (the static libraries it links are not LTO objects, and clang-tidy cannot
# read GCC's LTO flags) and no strip.
set(_bindings src/module.cpp src/core.cpp src/bind_scenario.cpp src/bind_mission.cpp
              src/bind_campaign.cpp src/bind_governor.cpp src/bind_readers.cpp src/bind_frames.cpp)
pybind11_add_module(ltsg_python MODULE NO_EXTRAS ${_bindings})
set_target_properties(ltsg_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/ltsg)
target_link_libraries(ltsg_python PRIVATE ltsg::run)
ltsg_register_layer(python "" SOURCES ${_bindings} src/core.hpp DEPENDS ltsg::run)
target_include_directories(ltsg_python PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(ltsg_python PRIVATE LTSG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(LTSG_SHARED_LIBS)  # <prefix>/lib/python3.X/dist-packages/ltsg -> <prefix>/lib
  set_target_properties(ltsg_python PROPERTIES INSTALL_RPATH "$ORIGIN/../../..")
endif()
ltsg_set_warnings(ltsg_python)

file(GLOB _py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ltsg/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/ltsg/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/ltsg/py.typed)
foreach(_f ${_py_sources})
  get_filename_component(_name ${_f} NAME)
  configure_file(${_f} ${CMAKE_CURRENT_BINARY_DIR}/ltsg/${_name} COPYONLY)
endforeach()

install(TARGETS ltsg_python LIBRARY DESTINATION ${LTSG_PYTHON_INSTALL_DIR}/ltsg COMPONENT python)
install(FILES ${_py_sources} DESTINATION ${LTSG_PYTHON_INSTALL_DIR}/ltsg COMPONENT python)

# Tests: one CTest test per pytest file, each with its own temporary directory.
if(LTSG_BUILD_TESTS AND LTSG_BUILD_APPS)
  execute_process(COMMAND ${LTSG_PYTHON} -c "import pytest, numpy"
                  RESULT_VARIABLE _pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(_pytest_missing)
    message(WARNING "${LTSG_PYTHON} lacks pytest or numpy (Debian python3-pytest, "
                    "python3-numpy; make deps): the Python module's tests are not run")
  else()
    file(GLOB _py_tests ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/pytest)
    foreach(_t ${_py_tests})
      get_filename_component(_name ${_t} NAME_WE)
      string(REGEX REPLACE "^test_" "" _name ${_name})
      add_test(NAME python.${_name}
               COMMAND ${LTSG_PYTHON} -m pytest -q -p no:cacheprovider
                       --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest/${_name} ${_t})
      set_tests_properties(python.${_name} PROPERTIES LABELS python TIMEOUT 600
        ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};LTSG_CLI=$<TARGET_FILE:ltsg_cli>;LTSG_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
    endforeach()
  endif()
endif()
