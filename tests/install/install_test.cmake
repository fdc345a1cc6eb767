# Installs the build tree into a scratch prefix and uses it as a user would, from outside the
# source tree: C++-only client projects (examples/) with find_package(ltsg), the governor-only
# one also through pkg-config, the installed ltsg on the installed scenarios and models, and the
# installed Python module.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/run)
if(NOT CONFIG)
  set(CONFIG Release)
endif()
set(RUN_DIR ${WORK_DIR}/run)
include(${CMAKE_CURRENT_LIST_DIR}/run_command.cmake)
# Fails when the executable or its link line names a file-format library or module.
function(expect_governor_only exe link_txt)
  execute_process(COMMAND readelf -d ${exe} OUTPUT_VARIABLE needed)
  set(_link "")
  if(link_txt)
    file(READ ${link_txt} _link)
  endif()
  foreach(lib hdf5 toml fmt nlohmann json ltsg_io ltsg_run ltsg_sim ltsg_learn torch)
    if(needed MATCHES "${lib}" OR _link MATCHES "${lib}")
      message(FATAL_ERROR "${exe} links ${lib}:\n${needed}\n${_link}")
    endif()
  endforeach()
endfunction()

set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --config ${CONFIG})

# 1. Governor only (LANGUAGES CXX, COMPONENTS governor): Eigen, no file-format library.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK_DIR}/governor_only -DGOVERNOR_ONLY=ON
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${CONFIG})
if(run_output MATCHES "HDF5|tomlplusplus|nlohmann|fmt")
  message(FATAL_ERROR "the governor component looked for more than Eigen:\n${run_output}")
endif()
run(${CMAKE_COMMAND} --build ${WORK_DIR}/governor_only --parallel 2)
run(${WORK_DIR}/governor_only/governor_only)
file(GLOB_RECURSE _link_txt ${WORK_DIR}/governor_only/CMakeFiles/governor_only.dir/link.txt)
expect_governor_only(${WORK_DIR}/governor_only/governor_only "${_link_txt}")

# 2. The same client through pkg-config (ltsg-governor.pc), no CMake.
find_program(CXX NAMES c++ g++ REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
execute_process(COMMAND pkg-config --cflags --libs ltsg-governor OUTPUT_VARIABLE pc
                RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config ltsg-governor failed (${rc})")
endif()
separate_arguments(pc UNIX_COMMAND "${pc}")
run(${CXX} -std=c++20 -O2 ${SOURCE_DIR}/examples/governor_only.cpp ${pc}
    -o ${WORK_DIR}/governor_only_pc)
run(${WORK_DIR}/governor_only_pc)
expect_governor_only(${WORK_DIR}/governor_only_pc "")

# 2a. The C99 flight example (examples/c) against the flight component, with CMake and with
#     pkg-config (ltsg-flight.pc): it decides as the installed ltsg simulate does.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK_DIR}/flight_c -DFLIGHT_C=ON
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${CONFIG})
if(run_output MATCHES "HDF5|tomlplusplus|nlohmann|fmt")
  message(FATAL_ERROR "the flight component looked for more than Eigen:\n${run_output}")
endif()
run(${CMAKE_COMMAND} --build ${WORK_DIR}/flight_c --parallel 2)
find_program(CC NAMES cc gcc REQUIRED)
execute_process(COMMAND pkg-config --cflags --libs ltsg-flight OUTPUT_VARIABLE pc_flight
                RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config ltsg-flight failed (${rc})")
endif()
separate_arguments(pc_flight UNIX_COMMAND "${pc_flight}")
run(${CC} -std=c99 -Wall -Werror -O2 ${SOURCE_DIR}/examples/c/fly_mission.c ${pc_flight}
    -o ${WORK_DIR}/fly_mission_pc)
run(${prefix}/bin/ltsg export-governor ${prefix}/share/ltsg/scenarios/leo.toml --governor ltsg
    --out ${WORK_DIR}/run/leo-ltsg.bin --quiet)
run(${prefix}/bin/ltsg simulate ${prefix}/share/ltsg/scenarios/leo.toml --governor ltsg --quiet
    --out ${WORK_DIR}/run/flight_leo)
foreach(_fly ${WORK_DIR}/flight_c/fly_mission ${WORK_DIR}/fly_mission_pc)
  expect_governor_only(${_fly} "")
  run(${_fly} ${WORK_DIR}/run/leo-ltsg.bin ${WORK_DIR}/run/flight_c.csv)
  expect_same_file(${WORK_DIR}/run/flight_leo/decisions.csv ${WORK_DIR}/run/flight_c.csv
                   "${_fly}: decisions against the installed ltsg simulate's")
endforeach()

# 2b. A full client through pkg-config (ltsg.pc): every module and its libraries.
execute_process(COMMAND pkg-config --cflags --libs ltsg OUTPUT_VARIABLE pc_full
                RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config ltsg failed (${rc})")
endif()
separate_arguments(pc_full UNIX_COMMAND "${pc_full}")
run(${CXX} -O2 ${SOURCE_DIR}/examples/embed_governor.cpp ${pc_full} -o ${WORK_DIR}/embed_pc)
run(${WORK_DIR}/embed_pc ${prefix}/share/ltsg/scenarios/leo.toml)

# 3. A full client (every component), also C++ only.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK_DIR}/full
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${CONFIG})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/full --parallel 2)
run(${WORK_DIR}/full/embed_governor ${prefix}/share/ltsg/scenarios/leo.toml)

# 4. The installed ltsg flies both governors on an installed scenario with the installed models,
#    and writes the report with the installed plotting script (LTSG_SCRIPTS_DIR unset).
unset(ENV{LTSG_SCRIPTS_DIR})
run(${prefix}/bin/ltsg simulate ${prefix}/share/ltsg/scenarios/leo.toml --governor ltsg,tsg
    --quiet --out ${WORK_DIR}/run/leo)
run(${prefix}/bin/ltsg report ${WORK_DIR}/run/leo)
if(NOT run_output MATCHES "report.md")
  message(FATAL_ERROR "ltsg report wrote no report.md: ${run_output}")
endif()
foreach(f leo/report.md leo/figures/trajectories_vnb.png leo/ltsg/summary.json
          leo/tsg/summary.json)
  if(NOT EXISTS ${WORK_DIR}/run/${f})
    message(FATAL_ERROR "the installed ltsg did not write ${f}")
  endif()
endforeach()
run(${prefix}/bin/ltsg train --help)

# 5. The installed Python module (when built) flies both governors on the installed scenario and
#    models, and gives the installed ltsg's results (PYTHONPATH: the installed package only).
if(PYTHON_INSTALL_DIR AND EXISTS ${prefix}/${PYTHON_INSTALL_DIR}/ltsg/__init__.py)
  set(ENV{PYTHONPATH} ${prefix}/${PYTHON_INSTALL_DIR})
  set(_py "import json, ltsg
assert ltsg.__file__.startswith('${prefix}'), ltsg.__file__
flown = ltsg.simulate('${prefix}/share/ltsg/scenarios/leo.toml', governor='ltsg,tsg')
for g, m in flown.items():
    cli = json.load(open('${WORK_DIR}/run/leo/' + g + '/summary.json'))
    assert m.summary['delta_v_km_s'] == cli['delta_v_km_s'], g
    assert m.success, g
print('python: ltsg', ltsg.__version__, 'from', ltsg.__file__)")
  run(${PYTHON} -c "${_py}")
  unset(ENV{PYTHONPATH})
endif()
# 6. The governor component as shared libraries (LTSG_SHARED_LIBS): a second build of that
#    component only, installed by its install components, serves the same flight client, which
#    links the .so files and prints what the static build's client printed.
run(${WORK_DIR}/governor_only/governor_only)
set(_static_output "${run_output}")
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/shared -DCMAKE_BUILD_TYPE=${CONFIG}
    -DLTSG_SHARED_LIBS=ON -DLTSG_BUILD_TESTS=OFF -DLTSG_BUILD_BENCHMARKS=OFF
    -DLTSG_BUILD_APPS=OFF -DLTSG_WITH_TORCH=OFF -DLTSG_BUILD_PYTHON=OFF)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/shared --parallel 2 --target ltsg_governor)
set(shared_prefix ${WORK_DIR}/shared_prefix)
run(${CMAKE_COMMAND} --install ${WORK_DIR}/shared --prefix ${shared_prefix} --component governor)
run(${CMAKE_COMMAND} --install ${WORK_DIR}/shared --prefix ${shared_prefix} --component devel)
if(NOT EXISTS ${shared_prefix}/lib/libltsg_governor.so OR EXISTS ${shared_prefix}/lib/libltsg_governor.a)
  message(FATAL_ERROR "the shared build installed no libltsg_governor.so (or a static one)")
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK_DIR}/governor_shared -DGOVERNOR_ONLY=ON
    -DCMAKE_PREFIX_PATH=${shared_prefix} -DCMAKE_BUILD_TYPE=${CONFIG})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/governor_shared --parallel 2)
execute_process(COMMAND readelf -d ${WORK_DIR}/governor_shared/governor_only OUTPUT_VARIABLE needed)
if(NOT needed MATCHES "libltsg_governor.so")
  message(FATAL_ERROR "the client does not link the shared governor:\n${needed}")
endif()
expect_governor_only(${WORK_DIR}/governor_shared/governor_only "")
run(${WORK_DIR}/governor_shared/governor_only)
if(NOT run_output STREQUAL _static_output)
  message(FATAL_ERROR "shared and static governors differ:\n${run_output}\nvs\n${_static_output}")
endif()

file(GLOB_RECURSE _installed RELATIVE ${prefix} ${prefix}/*)
list(LENGTH _installed _count)
message(STATUS "installed ${_count} files under ${prefix}")
