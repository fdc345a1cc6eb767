# The governor cross-built for an ARM target (flight/CMakeLists.txt with a toolchain file) and
# run under qemu-user decides as x86-64 does: for each governor file, every row of the C
# example's decision log equals the x86-64 build's (docs/flight.md, "Targets"). L-TSG files are
# exported with --inference-isa portable (x86-64's AVX kernels use FMA). With SCALAR=ON (armhf:
# no double-precision SIMD) the x86-64 reference is the flight project built natively with
# LTSG_FLIGHT_SCALAR_EIGEN, Eigen's scalar reduction order; otherwise the main build's FLY.
#   cmake -DTARGET=aarch64-linux-gnu|arm-linux-gnueabihf -DQEMU=qemu-aarch64|qemu-arm
#         -DNO_EXCEPTIONS=ON|OFF -DLTSG=... -DFLY=... -DSOURCE_DIR=... -DWORK_DIR=...
#         -P cross_test.cmake
# Exit 77 (skipped) when the cross compiler or qemu is not installed.
include(${CMAKE_CURRENT_LIST_DIR}/../install/run_command.cmake)
find_program(cross_cxx ${TARGET}-g++)
find_program(qemu ${QEMU})
if(NOT cross_cxx OR NOT qemu)
  message(STATUS "${TARGET}-g++ or ${QEMU} not installed (scripts/install-deps.sh): skipped")
  cmake_language(EXIT 77)
endif()
file(MAKE_DIRECTORY ${WORK_DIR})
set(RUN_DIR ${WORK_DIR})
set(launcher "")
find_program(ccache ccache)
if(ccache)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${ccache} -DCMAKE_C_COMPILER_LAUNCHER=${ccache})
endif()
if(SCALAR)
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/flight -B ${WORK_DIR}/x86_64_scalar
      -DLTSG_FLIGHT_SCALAR_EIGEN=ON ${launcher})
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/x86_64_scalar --parallel 2 --target fly_mission)
  set(FLY ${WORK_DIR}/x86_64_scalar/fly_mission)
endif()
string(TIMESTAMP t0 "%s")
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/flight -B ${WORK_DIR}/build
    -DCMAKE_TOOLCHAIN_FILE=${SOURCE_DIR}/cmake/toolchains/${TARGET}.cmake
    -DLTSG_FLIGHT_NO_EXCEPTIONS=${NO_EXCEPTIONS} ${launcher})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build --parallel 2 --target fly_mission)
string(TIMESTAMP t1 "%s")
math(EXPR build_s "${t1} - ${t0}")
message(STATUS "${TARGET} build: ${build_s} s (no exceptions: ${NO_EXCEPTIONS})")
foreach(case leo:tsg leo:ltsg molniya:tsg molniya:ltsg)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 scenario)
  list(GET parts 1 governor)
  set(gov ${WORK_DIR}/${scenario}-${governor}.bin)
  run(${LTSG} export-governor ${SOURCE_DIR}/scenarios/${scenario}.toml --governor ${governor}
      --inference-isa portable --out ${gov} --quiet)
  run(${FLY} ${gov} ${WORK_DIR}/${scenario}-${governor}-x86_64.csv)
  string(TIMESTAMP t0 "%s")
  run(${QEMU} ${WORK_DIR}/build/fly_mission ${gov} ${WORK_DIR}/${scenario}-${governor}-${TARGET}.csv)
  string(TIMESTAMP t1 "%s")
  math(EXPR run_s "${t1} - ${t0}")
  expect_same_file(${WORK_DIR}/${scenario}-${governor}-x86_64.csv
                   ${WORK_DIR}/${scenario}-${governor}-${TARGET}.csv
                   "${scenario} ${governor}: ${TARGET}'s decisions against x86-64's")
  message(STATUS "${scenario} ${governor}: ${same_file_rows} rows equal on ${TARGET} "
                 "(${run_s} s under qemu)")
endforeach()
