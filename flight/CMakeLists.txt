# SPDX-License-Identifier: MIT
# The governor for flight targets (docs/flight.md): the governor component, the learned
# predictor's Eigen network and the C interface, built from this source tree with nothing but
# a C++20 compiler and Eigen's headers, natively or with a toolchain file:
#   cmake -S flight -B build-aarch64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake
#   cmake --build build-aarch64
# Floating point: -ffp-contract=off, so that no compiler fuses a*b + c into one FMA where the
# x86-64 baseline build cannot (aarch64 has FMA in its base ISA); with it the decisions on
# aarch64 and armhf equal x86-64's bit for bit (tests/flight/cross_test.cmake). The one
# exception is x86-64's AVX2 and AVX-512 LSTM kernels, FMA by design as in the main build; a
# governor file exported with --inference-isa portable runs the portable kernel everywhere.
cmake_minimum_required(VERSION 3.22)
project(ltsg_flight LANGUAGES C CXX)
set(CMAKE_CXX_EXTENSIONS OFF)

get_filename_component(LTSG_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
include(${LTSG_ROOT}/cmake/governor_sources.cmake)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(LTSG_EIGEN_INCLUDE_DIR /usr/include/eigen3 CACHE PATH
    "Eigen's headers (architecture-independent; the host's serve every target)")
if(NOT EXISTS ${LTSG_EIGEN_INCLUDE_DIR}/Eigen/Core)
  message(FATAL_ERROR "Eigen not found in LTSG_EIGEN_INCLUDE_DIR=${LTSG_EIGEN_INCLUDE_DIR}")
endif()
option(LTSG_FLIGHT_NO_EXCEPTIONS "Build with -fno-exceptions -fno-rtti (docs/flight.md)" OFF)
# armhf (ARMv7 VFP/NEON) has no double-precision SIMD, so Eigen runs its reductions in scalar
# order there; an x86-64 build with this option takes the same order (docs/flight.md, "Targets").
option(LTSG_FLIGHT_SCALAR_EIGEN "Define EIGEN_DONT_VECTORIZE (scalar reductions)" OFF)

set(_sources "")
foreach(_m IN LISTS LTSG_FLIGHT_MODULES)
  foreach(_s IN LISTS LTSG_SOURCES_${_m})
    list(APPEND _sources ${LTSG_ROOT}/src/${_s})
  endforeach()
endforeach()
add_library(ltsg_flight_governor STATIC ${_sources})
target_include_directories(ltsg_flight_governor PUBLIC ${LTSG_ROOT}/include
                           PRIVATE ${LTSG_ROOT}/src)
target_include_directories(ltsg_flight_governor SYSTEM PUBLIC ${LTSG_EIGEN_INCLUDE_DIR})
target_compile_features(ltsg_flight_governor PUBLIC cxx_std_20)
target_compile_options(ltsg_flight_governor PRIVATE -Wall -Wextra)
# Eigen's NEON packets fuse their multiply-adds (vfmaq) when the target has FMA; without the
# feature macro they multiply and add, as SSE2 does.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
  target_compile_options(ltsg_flight_governor PUBLIC -U__ARM_FEATURE_FMA)
endif()
foreach(_s IN LISTS _sources)
  if(NOT (_s MATCHES "lstm_kernel.cpp$" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64"))
    set_source_files_properties(${_s} PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
  endif()
endforeach()
if(LTSG_FLIGHT_SCALAR_EIGEN)
  target_compile_definitions(ltsg_flight_governor PUBLIC EIGEN_DONT_VECTORIZE)
endif()
if(LTSG_FLIGHT_NO_EXCEPTIONS)
  target_compile_options(ltsg_flight_governor PRIVATE -fno-exceptions -fno-rtti)
endif()

# The C99 example (examples/c/fly_mission.c) and the instruction-count probe.
add_executable(fly_mission ${LTSG_ROOT}/examples/c/fly_mission.c)
set_target_properties(fly_mission PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(fly_mission PRIVATE -Wall -Wextra -Werror)
target_link_libraries(fly_mission PRIVATE ltsg_flight_governor m)
add_executable(count_update ${LTSG_ROOT}/examples/c/count_update.c)
set_target_properties(count_update PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(count_update PRIVATE -Wall -Wextra -Werror)
target_link_libraries(count_update PRIVATE ltsg_flight_governor m)
if(CMAKE_CROSSCOMPILING)
  # Static executables: qemu-user then needs no target sysroot at run time.
  target_link_options(fly_mission PRIVATE -static)
  target_link_options(count_update PRIVATE -static)
endif()
