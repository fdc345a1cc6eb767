# The C99 example (examples/c/fly_mission.c) flies each governor file's reference mission from
# its own loop and writes the decisions as `ltsg simulate` writes decisions.csv: the two must be
# the same text (every shift to 17 digits, every verdict and the work), on LEO and Molniya, TSG
# and L-TSG. docs/flight.md, "Decision logs".
#   cmake -DLTSG=... -DFLY=... -DSOURCE_DIR=... -DWORK_DIR=... -P c_example_test.cmake
include(${CMAKE_CURRENT_LIST_DIR}/../install/run_command.cmake)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(RUN_DIR ${WORK_DIR})
foreach(scenario leo molniya)
  run(${LTSG} simulate ${SOURCE_DIR}/scenarios/${scenario}.toml --governor tsg,ltsg
      --out ${WORK_DIR}/${scenario} --quiet)
  foreach(governor tsg ltsg)
    set(gov ${WORK_DIR}/${scenario}-${governor}.bin)
    run(${LTSG} export-governor ${SOURCE_DIR}/scenarios/${scenario}.toml --governor ${governor}
        --out ${gov} --quiet)
    run(${FLY} ${gov} ${WORK_DIR}/${scenario}-${governor}.csv)
    expect_same_file(${WORK_DIR}/${scenario}/${governor}/decisions.csv
                     ${WORK_DIR}/${scenario}-${governor}.csv
                     "${scenario} ${governor}: the C example's decisions against ltsg simulate's")
    message(STATUS "${scenario} ${governor}: ${same_file_rows} rows equal")
  endforeach()
endforeach()
