# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.22)
project(ltsg VERSION 0.1.0 LANGUAGES C CXX DESCRIPTION "Learning-based Time Shift Governor for spacecraft rendezvous")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LTSG_BUILD_TESTS "Build the unit tests" ON)
option(LTSG_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(LTSG_BUILD_APPS "Build the ltsg command-line program" ON)
option(LTSG_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(LTSG_WITH_TORCH "Build LibTorch training (ltsg::learn_torch, ltsg-train, their tests)" ON)
option(LTSG_TEST_SHARDS "One CTest test per gtest shard instead of per test case (cmake/LtsgHelpers.cmake)" OFF)
option(LTSG_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (ON in CI)" OFF)
option(LTSG_SHARED_LIBS "Build the ltsg modules as shared libraries (docs/install.md)" OFF)
set(LTSG_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address;undefined")
option(LTSG_SANITIZE_SCOPE "With ASan, also detect stack use after scope (4x slower missions)" ON)
option(LTSG_BUILD_PYTHON "Build the Python module when pybind11 is found (not with sanitizers or fuzzing)" ON)
option(LTSG_CCACHE "Compile through ccache when it is installed (README \"Development\")" ON)
if(LTSG_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(LTSG_CCACHE_PROGRAM ccache)
  if(LTSG_CCACHE_PROGRAM)
    # Paths below this checkout are hashed relative to it (CCACHE_BASEDIR), so any clone, built
    # with make or with cmake --build, hits the entries of an earlier one.
    set(_ccache ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1
                ${LTSG_CCACHE_PROGRAM})
    set(CMAKE_C_COMPILER_LAUNCHER ${_ccache})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${_ccache})
  endif()
endif()

# lld links a sanitized test executable (170 MB, mostly debug information) 3x faster than
# GNU ld; it changes no compiled object, so the ccache entries stay valid.
option(LTSG_LLD "Link with lld when the compiler accepts -fuse-ld=lld (README \"Development\")" ON)
if(LTSG_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX "-fuse-ld=lld" LTSG_HAS_LLD)
  if(LTSG_HAS_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
if(LTSG_SHARED_LIBS)
  # Installed programs find the installed libraries beside them, wherever the prefix is.
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
include(LtsgHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)

# Version and commit recorded in every manifest.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE LTSG_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT LTSG_GIT_COMMIT)
  set(LTSG_GIT_COMMIT "unknown")
endif()
configure_file(cmake/build_info.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/ltsg/build_info.hpp @ONLY)
configure_file(cmake/build_info.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp @ONLY)

# The interpreter of ltsg report's figures and of the Python module: Debian's /usr/bin/python3
# (python3-matplotlib, python3-numpy) when present, else python3 on the PATH; the environment
# variable LTSG_PYTHON overrides it for report at run time.
if(EXISTS /usr/bin/python3)
  set(_python /usr/bin/python3)
else()
  find_program(_python NAMES python3 python)
endif()
set(LTSG_PYTHON "${_python}" CACHE FILEPATH "Python interpreter of ltsg report and the Python module")
# lib/python3.X/dist-packages: on the path of Debian's interpreter for the prefixes /usr/local
# and /usr.
execute_process(COMMAND ${LTSG_PYTHON} -c "import sys; print('%d.%d' % sys.version_info[:2])"
                OUTPUT_VARIABLE _pyver OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT _pyver)
  set(_pyver 3)
endif()
set(LTSG_PYTHON_INSTALL_DIR "lib/python${_pyver}/dist-packages" CACHE STRING
    "Where the ltsg Python package is installed, relative to the prefix")

add_subdirectory(src)
if(LTSG_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps/ltsg)
endif()
if(LTSG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LTSG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(LTSG_FUZZ)
  add_subdirectory(fuzz)
endif()
if(LTSG_BUILD_PYTHON AND NOT LTSG_SANITIZE AND NOT LTSG_FUZZ)
  set(PYBIND11_FINDPYTHON ON)
  set(Python_EXECUTABLE ${LTSG_PYTHON})
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "pybind11 not found (Debian pybind11-dev): the Python module is not built")
  endif()
endif()

# Package config: find_package(ltsg [COMPONENTS governor sim learn mpc io run]) (docs/install.md).
# Install components: each package component's libraries and export file, and "devel" (headers,
# CMake and pkg-config files): `cmake --install B --component governor --component devel`
# installs what flight code needs.
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ltsg DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT devel)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/ltsg/build_info.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ltsg COMPONENT devel)
foreach(_component governor sim learn flight mpc io run)
  install(EXPORT ltsg-${_component}-targets NAMESPACE ltsg::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ltsg COMPONENT ${_component})
endforeach()
# pkg-config for the governor component (flight code built without CMake).
# Relocatable: the prefix is found from the .pc file's own directory.
file(RELATIVE_PATH LTSG_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(cmake/ltsg-governor.pc.in ${CMAKE_CURRENT_BINARY_DIR}/ltsg-governor.pc @ONLY)
configure_file(cmake/ltsg-flight.pc.in ${CMAKE_CURRENT_BINARY_DIR}/ltsg-flight.pc @ONLY)
# ...and for the whole library (ltsg.pc): the modules in link order, dependents first.
set(LTSG_PC_LIBS "")
foreach(_m run io record config digest mpc flight learn sim governor constraints control astro common)
  string(APPEND LTSG_PC_LIBS " -lltsg_${_m}")
endforeach()
string(STRIP "${LTSG_PC_LIBS}" LTSG_PC_LIBS)
configure_file(cmake/ltsg.pc.in ${CMAKE_CURRENT_BINARY_DIR}/ltsg.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ltsg-governor.pc ${CMAKE_CURRENT_BINARY_DIR}/ltsg-flight.pc
              ${CMAKE_CURRENT_BINARY_DIR}/ltsg.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT devel)
configure_package_config_file(cmake/ltsgConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ltsgConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ltsg)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ltsgConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ltsgConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/ltsgConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ltsg COMPONENT devel)
# share/ltsg: the scenarios and, beside them, the shipped models they name (models/<scenario>,
# as DefaultModelDir looks for them), so the installed ltsg flies --governor ltsg as is; the
# family files (their base scenarios are ../scenarios/). Not the work directories of ltsg learn
# (models/NAME.learn/: datasets and checkpoints).
install(DIRECTORY scenarios families models DESTINATION ${CMAKE_INSTALL_DATADIR}/ltsg
        PATTERN "*.learn" EXCLUDE PATTERN "*.work" EXCLUDE)

# The layering check's input (cmake/check_layering.cmake): every library and program registered
# by ltsg_register_layer above.
get_property(_layers GLOBAL PROPERTY LTSG_LAYERS)
string(JOIN "" _layers ${_layers})
file(WRITE ${PROJECT_BINARY_DIR}/layers.cmake "${_layers}")

# `make package`: one Debian package of everything `cmake --install` puts in place (the CLI,
# libraries, headers, CMake and pkg-config files, the Python module, man pages, scenarios and
# models), for /usr (docs/install.md, "Debian package"). Runtime libraries come from
# dpkg-shlibdeps; building a client needs the -dev packages of the headers' dependencies.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ltsg)
set(CPACK_PACKAGE_VENDOR "ltsg")
set(CPACK_PACKAGE_CONTACT "ltsg maintainers <maintainers@users.noreply.github.com>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "constraint-enforcing rendezvous and docking guidance with a learning-based Time Shift Governor")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libeigen3-dev, libfmt-dev, libtomlplusplus-dev, nlohmann-json3-dev, libhdf5-dev, coinor-libclp-dev, libssl-dev, pkg-config")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-numpy, python3-matplotlib, python3-plotly, python3-h5py")
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)
include(CPack)
