find_package(GTest REQUIRED)
include(GoogleTest)

add_library(ltsg_testing STATIC testing/fixtures.cpp testing/cli.cpp)
target_include_directories(ltsg_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ltsg_testing PUBLIC ltsg::ltsg GTest::gtest)
target_compile_definitions(ltsg_testing PUBLIC LTSG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ltsg_apply_sanitizers(ltsg_testing)

# SHARDS: processes per executable under LTSG_TEST_SHARDS (the sanitizer pass), about one per
# 2 min of its cases there.
ltsg_add_test(common statistics)
ltsg_add_test(astro kepler)
ltsg_add_test(astro orbital_elements)
ltsg_add_test(astro ephemeris)
ltsg_add_test(astro frames)
ltsg_add_test(astro epoch)
ltsg_add_test(astro integrators)
ltsg_add_test(control linearization)
ltsg_add_test(control zoh)
ltsg_add_test(control dare)
ltsg_add_test(control gain_schedule)
ltsg_add_test(constraints constraint_set)
ltsg_add_test(governor prediction)
ltsg_add_test(governor tsg_bisection)
ltsg_add_test(governor certificate SHARDS 3)
ltsg_add_test(governor hybrid_governor)
ltsg_add_test(governor hot_path_allocation)
ltsg_add_test(governor verified_shift)
ltsg_add_test(sim random)
ltsg_add_test(sim mission_counters)
ltsg_add_test(sim dispersion)
ltsg_add_test(sim mission SHARDS 2)
ltsg_add_test(sim faults)
ltsg_add_test(sim runtime_assurance SHARDS 2)
ltsg_add_test(mpc polytopes)
ltsg_add_test(mpc linear_program)
ltsg_add_test(mpc mpc_guidance)
ltsg_add_test(digest sha256)
ltsg_add_test(config scenario)
ltsg_add_test(config family)
ltsg_add_test(io results)
ltsg_add_test(io results_file LIBS HDF5::HDF5)
ltsg_add_test(io campaign SHARDS 4)
ltsg_add_test(io dataset LIBS HDF5::HDF5 SHARDS 4)
ltsg_add_test(io model_file)
ltsg_add_test(run output_lock)
ltsg_add_test(run report)
ltsg_add_test(learn features)
ltsg_add_test(learn lstm_predictor)
ltsg_add_test(learn inference_decisions)
ltsg_add_test(flight governor_file)
# Targets linking LibTorch: LeakSanitizer reports LibTorch's own static allocations, so leak
# checks are off for them only (ASan and UBSan stay on).
if(LTSG_WITH_TORCH)
  ltsg_add_test(learn lstm_network LIBS ltsg::learn_torch LABELS torch)
  ltsg_add_test(learn trainer LIBS ltsg::learn_torch LABELS torch)
endif()
if(TARGET ltsg_cli)
  ltsg_add_test(apps cli SHARDS 6)
  target_compile_definitions(apps_cli_test PRIVATE LTSG_CLI_PATH="$<TARGET_FILE:ltsg_cli>")
  ltsg_add_test(apps output_integrity SHARDS 4)
  target_compile_definitions(apps_output_integrity_test PRIVATE LTSG_CLI_PATH="$<TARGET_FILE:ltsg_cli>")
  ltsg_add_test(apps hostile_cases LIBS HDF5::HDF5 SHARDS 4)
  target_compile_definitions(apps_hostile_cases_test PRIVATE LTSG_CLI_PATH="$<TARGET_FILE:ltsg_cli>")
  # A full disk for one file at a time (LD_PRELOAD; not instrumented, it only counts bytes).
  add_library(ltsg_enospc_shim MODULE testing/enospc_shim.c)
  target_link_libraries(ltsg_enospc_shim PRIVATE ${CMAKE_DL_LIBS})
  ltsg_add_test(apps full_disk SHARDS 2)
  target_compile_definitions(apps_full_disk_test PRIVATE LTSG_CLI_PATH="$<TARGET_FILE:ltsg_cli>"
                             LTSG_ENOSPC_SHIM="$<TARGET_FILE:ltsg_enospc_shim>")
  add_dependencies(apps_full_disk_test ltsg_enospc_shim)
  if(TARGET ltsg_train_cli)  # `ltsg train` runs ltsg-train from beside ltsg
    add_dependencies(apps_cli_test ltsg_train_cli)
    add_dependencies(apps_output_integrity_test ltsg_train_cli)
    add_dependencies(apps_full_disk_test ltsg_train_cli)
    add_dependencies(apps_hostile_cases_test ltsg_train_cli)
  endif()
  # results.h5 through h5py and report.html in headless Chromium (exit 77: no Chromium).
  add_test(NAME apps.report_in_browser
           COMMAND ${LTSG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/apps/report_browser_test.py
                   $<TARGET_FILE:ltsg_cli> ${CMAKE_CURRENT_BINARY_DIR}/report_browser_test)
  set_tests_properties(apps.report_in_browser PROPERTIES LABELS "browser;python" TIMEOUT 600
                       SKIP_RETURN_CODE 77 ENVIRONMENT "LTSG_PYTHON=${LTSG_PYTHON}")
  # scripts/dagger.py at toy size: one DAgger round, reproducible, resumable.
  add_test(NAME apps.dagger_loop
           COMMAND ${LTSG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/apps/dagger_test.py
                   $<TARGET_FILE:ltsg_cli> ${CMAKE_CURRENT_BINARY_DIR}/dagger_test)
  set_tests_properties(apps.dagger_loop PROPERTIES LABELS "python" TIMEOUT 900)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
    target_compile_definitions(apps_cli_test PRIVATE LTSG_TEST_MPI=1
                               LTSG_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endif()

# The installed package used as a user would (tests/install/install_test.cmake).
add_test(NAME install.embed_governor_against_installed_package
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
                 -DCONFIG=$<CONFIG>
                 -DPYTHON=${LTSG_PYTHON}
                 "-DPYTHON_INSTALL_DIR=$<$<TARGET_EXISTS:ltsg_python>:${LTSG_PYTHON_INSTALL_DIR}>"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(install.embed_governor_against_installed_package PROPERTIES
                     LABELS install TIMEOUT 600)
# The Debian package of `make package`, unpacked into a scratch root (tests/install/deb_test.cmake).
find_program(LTSG_DPKG_DEB dpkg-deb)
if(LTSG_DPKG_DEB)
  add_test(NAME install.debian_package_flies_and_serves_a_client
           COMMAND ${CMAKE_COMMAND}
                   -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/deb_test
                   -DPYTHON=${LTSG_PYTHON}
                   "-DPYTHON_INSTALL_DIR=$<$<TARGET_EXISTS:ltsg_python>:${LTSG_PYTHON_INSTALL_DIR}>"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/deb_test.cmake)
  set_tests_properties(install.debian_package_flies_and_serves_a_client PROPERTIES
                       LABELS install TIMEOUT 900)
endif()

# No module includes a header of a module it does not link (docs/architecture.md).
add_test(NAME Layering.EveryIncludeIsWithinTheModulesDependencies
         COMMAND ${CMAKE_COMMAND} -DLAYERS=${PROJECT_BINARY_DIR}/layers.cmake
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
set_tests_properties(Layering.EveryIncludeIsWithinTheModulesDependencies PROPERTIES LABELS layering)

# The flight profile (docs/flight.md): the C99 example against the in-tree library, its decisions
# against ltsg simulate's, and the ARM builds under qemu-user against x86-64's.
# A C99 program of examples/ on the flight component, built as flight users build it.
function(ltsg_add_c_example name source)
  add_executable(${name} ${PROJECT_SOURCE_DIR}/examples/${source})
  set_target_properties(${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(${name} PRIVATE ltsg::flight)
  ltsg_apply_sanitizers(${name})
endfunction()
ltsg_add_c_example(fly_mission c/fly_mission.c)
if(TARGET ltsg_cli)
  add_test(NAME flight.c_example_matches_simulate
           COMMAND ${CMAKE_COMMAND} -DLTSG=$<TARGET_FILE:ltsg_cli> -DFLY=$<TARGET_FILE:fly_mission>
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/c_example
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/flight/c_example_test.cmake)
  set_tests_properties(flight.c_example_matches_simulate PROPERTIES LABELS flight TIMEOUT 600)
  foreach(_t aarch64-linux-gnu:qemu-aarch64:ON:OFF arm-linux-gnueabihf:qemu-arm:OFF:ON)
    string(REPLACE ":" ";" _p ${_t})
    list(GET _p 0 _target)
    list(GET _p 1 _qemu)
    list(GET _p 2 _noexc)
    list(GET _p 3 _scalar)
    add_test(NAME flight.${_target}_decisions_equal_x86_64
             COMMAND ${CMAKE_COMMAND} -DTARGET=${_target} -DQEMU=${_qemu} -DNO_EXCEPTIONS=${_noexc}
                     -DSCALAR=${_scalar}
                     -DLTSG=$<TARGET_FILE:ltsg_cli> -DFLY=$<TARGET_FILE:fly_mission>
                     -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cross_${_target}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/flight/cross_test.cmake)
    set_tests_properties(flight.${_target}_decisions_equal_x86_64 PROPERTIES
                         LABELS "flight;cross" TIMEOUT 1200 SKIP_RETURN_CODE 77)
  endforeach()
endif()
# The cFS-style application skeleton with its desktop shim (examples/cfs).
ltsg_add_c_example(ltsg_gov_app cfs/ltsg_gov_app.c)
if(TARGET ltsg_cli)
  add_test(NAME flight.cfs_app_skeleton_docks
           COMMAND ${CMAKE_COMMAND} -E env sh -c
                   "$<TARGET_FILE:ltsg_cli> export-governor ${PROJECT_SOURCE_DIR}/scenarios/leo.toml --out ${CMAKE_CURRENT_BINARY_DIR}/cfs_leo.bin --quiet && $<TARGET_FILE:ltsg_gov_app> ${CMAKE_CURRENT_BINARY_DIR}/cfs_leo.bin")
  set_tests_properties(flight.cfs_app_skeleton_docks PROPERTIES LABELS flight TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "done: t_back = 0.000000 s, 0 unverified updates")
endif()
