# `make package` as a user meets it: the .deb CPack builds from this build tree, unpacked into a
# scratch root (dpkg -x, no root needed), flies a mission with its own ltsg on its own scenario
# and models, serves a C++-only client that does not set the C++ standard, and its Python module
# finds its own shipped data (ltsg.data).
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(RUN_DIR ${WORK_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/run_command.cmake)

run(cpack -G DEB --config ${BUILD_DIR}/CPackConfig.cmake -B ${WORK_DIR}/pkg)
file(GLOB deb ${WORK_DIR}/pkg/ltsg_*.deb)
if(NOT deb)
  message(FATAL_ERROR "cpack wrote no .deb in ${WORK_DIR}/pkg")
endif()
run(dpkg-deb --info ${deb})
foreach(field "Package: ltsg" "Depends: .*libhdf5" "Depends: .*coinor-libclp")
  if(NOT run_output MATCHES "${field}")
    message(FATAL_ERROR "the package's control lacks ${field}:\n${run_output}")
  endif()
endforeach()
set(root ${WORK_DIR}/root)
run(dpkg-deb -x ${deb} ${root})
foreach(f usr/bin/ltsg usr/share/man/man1/ltsg.1 usr/lib/pkgconfig/ltsg.pc
          usr/lib/pkgconfig/ltsg-governor.pc usr/lib/cmake/ltsg/ltsgConfig.cmake
          usr/include/ltsg/governor/tsg_bisection.hpp usr/share/ltsg/scenarios/leo.toml
          usr/share/ltsg/models/leo/model.json usr/share/ltsg/scripts/report_html.py
          usr/share/ltsg/families/leo.toml)
  if(NOT EXISTS ${root}/${f})
    message(FATAL_ERROR "the package does not hold ${f}")
  endif()
endforeach()

# Its ltsg flies its own scenario with its own models.
run(${root}/usr/bin/ltsg simulate ${root}/usr/share/ltsg/scenarios/leo.toml --governor ltsg,tsg
    --quiet --out ${WORK_DIR}/fly)
file(READ ${WORK_DIR}/fly/ltsg/summary.json summary)
if(NOT summary MATCHES "\"status\": \"success\"")
  message(FATAL_ERROR "the packaged ltsg did not dock:\n${summary}")
endif()

# The packaged family model flies a family orbit of its own scenarios (leo_sso: 550 km).
run(${root}/usr/bin/ltsg simulate ${root}/usr/share/ltsg/scenarios/leo_sso.toml --governor ltsg
    --models ${root}/usr/share/ltsg/models/leo_family --quiet --out ${WORK_DIR}/fly_family)
file(READ ${WORK_DIR}/fly_family/summary.json summary)
if(NOT summary MATCHES "\"violations\": 0")
  message(FATAL_ERROR "the packaged family model flew with violations:\n${summary}")
endif()

# A LANGUAGES CXX client that never sets CMAKE_CXX_STANDARD (examples/CMakeLists.txt).
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK_DIR}/client
    -DCMAKE_PREFIX_PATH=${root}/usr -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/client --parallel 2)
run(${WORK_DIR}/client/embed_governor ${root}/usr/share/ltsg/scenarios/leo.toml)
if(NOT run_output MATCHES "after one period: t_back = 0.00000 s")
  message(FATAL_ERROR "the client built on the package did not dock:\n${run_output}")
endif()

# Its Python module finds its own data.
if(PYTHON_INSTALL_DIR AND EXISTS ${root}/usr/${PYTHON_INSTALL_DIR}/ltsg/__init__.py)
  set(ENV{PYTHONPATH} ${root}/usr/${PYTHON_INSTALL_DIR})
  unset(ENV{LTSG_DATA_DIR})
  run(${PYTHON} -c "import ltsg, os
path = ltsg.data.scenario('leo')
assert path.startswith('${root}/usr/share/ltsg/'), path
m = ltsg.simulate(path, governor='tsg')
assert m.success
print('python from the package:', ltsg.__file__, path)")
endif()
