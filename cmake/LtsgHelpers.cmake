# ltsg_add_module(NAME SOURCES... [DEPENDS targets...] [PRIVATE_DEPENDS targets...])
# Builds library ltsg_<NAME> (static, or shared with LTSG_SHARED_LIBS) with alias ltsg::<NAME>,
# exported with the package and installed in the install component of its package component.
function(ltsg_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion)
  if(LTSG_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

function(ltsg_apply_sanitizers target)
  if(LTSG_SANITIZE)
    list(JOIN LTSG_SANITIZE "," _san)
    target_compile_options(${target} PRIVATE -fsanitize=${_san} -fno-omit-frame-pointer
                           -fno-sanitize-recover=all)
    # Poisoning every stack temporary of the Eigen kernels makes the missions 4x slower under
    # ASan (README "Development"); LTSG_SANITIZE_SCOPE=OFF keeps every other ASan check.
    if("address" IN_LIST LTSG_SANITIZE AND NOT LTSG_SANITIZE_SCOPE)
      target_compile_options(${target} PRIVATE -fno-sanitize-address-use-after-scope)
    endif()
    target_link_options(${target} PRIVATE -fsanitize=${_san})
  endif()
endfunction()

# ltsg_register_layer(NAME HEADERS_OF SOURCES... DEPENDS targets...): records a library for the
# layering check (cmake/check_layering.cmake): its files (SOURCES and the headers of module
# HEADERS_OF) and the ltsg modules it links. Every ltsg library registers, modules or not.
function(ltsg_register_layer name headers_of)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  set(_deps "")
  foreach(d IN LISTS ARG_DEPENDS)
    if(d MATCHES "^ltsg::(.*)$")
      list(APPEND _deps ${CMAKE_MATCH_1})
    endif()
  endforeach()
  set(_files "")
  foreach(src IN LISTS ARG_SOURCES)
    get_filename_component(src ${src} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
    list(APPEND _files ${src})
  endforeach()
  if(headers_of)
    file(GLOB _headers ${PROJECT_SOURCE_DIR}/include/ltsg/${headers_of}/*.hpp
         ${CMAKE_CURRENT_SOURCE_DIR}/${headers_of}/*.hpp)
    list(APPEND _files ${_headers})
  endif()
  list(JOIN _deps " " _deps)  # no semicolons: the property is itself a list
  list(JOIN _files " " _files)
  set_property(GLOBAL APPEND PROPERTY LTSG_LAYERS
    "set(LTSG_DEPS_${name} ${_deps})\nset(LTSG_FILES_${name} ${_files})\nlist(APPEND LTSG_MODULES ${name})\n")
endfunction()

function(ltsg_add_module name)
  cmake_parse_arguments(ARG "" "COMPONENT" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  if(NOT ARG_COMPONENT)
    set(ARG_COMPONENT ${name})
  endif()
  if(LTSG_SHARED_LIBS)
    add_library(ltsg_${name} SHARED ${ARG_SOURCES})
  else()
    add_library(ltsg_${name} STATIC ${ARG_SOURCES})
  endif()
  add_library(ltsg::${name} ALIAS ltsg_${name})
  set_target_properties(ltsg_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(ltsg_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(ltsg_${name} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  # The headers are C++20: a client of the package compiles them as such without being told.
  target_compile_features(ltsg_${name} PUBLIC cxx_std_20)
  ltsg_register_layer(${name} ${name} SOURCES ${ARG_SOURCES} DEPENDS ${ARG_DEPENDS} ${ARG_PRIVATE_DEPENDS})
  ltsg_set_warnings(ltsg_${name})
  ltsg_apply_sanitizers(ltsg_${name})
  # One export set per package component (cmake/ltsgConfig.cmake.in).
  install(TARGETS ltsg_${name} EXPORT ltsg-${ARG_COMPONENT}-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ${ARG_COMPONENT}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ${ARG_COMPONENT})
endfunction()

# ltsg_add_test(MODULE FILE [LIBS targets...] [LABELS ...] [SHARDS n]):
# tests/<MODULE>/<FILE>_test.cpp -> <MODULE>_<FILE>_test. One CTest test per test case; with
# LTSG_TEST_SHARDS=ON, one per gtest shard (SHARDS of them, default 1) instead, so that the
# cases of a shard share one process and the shipped models and certificates it builds once
# (the sanitizer pass, where a certificate takes 5 to 35 s; Makefile "test-sanitize").
function(ltsg_add_test module file)
  cmake_parse_arguments(ARG "" "SHARDS" "LIBS;LABELS" ${ARGN})
  set(target ${module}_${file}_test)
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${module}/${file}_test.cpp)
  target_link_libraries(${target} PRIVATE ltsg::ltsg ltsg_testing GTest::gtest_main ${ARG_LIBS})
  ltsg_set_warnings(${target})
  ltsg_apply_sanitizers(${target})
  set(_env "")
  if("torch" IN_LIST ARG_LABELS)
    set(_env ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  if(NOT LTSG_TEST_SHARDS)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS "${module};${ARG_LABELS}" ${_env})
    return()
  endif()
  if(NOT ARG_SHARDS)
    set(ARG_SHARDS 1)
  endif()
  math(EXPR _last "${ARG_SHARDS} - 1")
  foreach(i RANGE ${_last})
    set(_name ${target}.shard${i}of${ARG_SHARDS})
    add_test(NAME ${_name} COMMAND ${target})
    set(_shard_env GTEST_TOTAL_SHARDS=${ARG_SHARDS} GTEST_SHARD_INDEX=${i})
    if("torch" IN_LIST ARG_LABELS)
      list(APPEND _shard_env "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
    endif()
    set_tests_properties(${_name} PROPERTIES LABELS "${module};${ARG_LABELS}"
                         ENVIRONMENT "${_shard_env}")
  endforeach()
endfunction()
