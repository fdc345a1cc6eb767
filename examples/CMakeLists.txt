# Built against the *installed* ltsg package, as a user's project would be: C++ only.
#   cmake -S examples -B b -DCMAKE_PREFIX_PATH=PREFIX                      both examples
#   cmake -S examples -B b -DCMAKE_PREFIX_PATH=PREFIX -DGOVERNOR_ONLY=ON   flight code only:
#     find_package(ltsg COMPONENTS governor) needs Eigen and nothing else
#   cmake -S examples -B b -DCMAKE_PREFIX_PATH=PREFIX -DFLIGHT_C=ON       the C99 flight example:
#     find_package(ltsg COMPONENTS flight), Eigen only (docs/flight.md)
cmake_minimum_required(VERSION 3.22)
project(ltsg_examples LANGUAGES CXX)
# No CMAKE_CXX_STANDARD: the package's targets carry C++20 (cxx_std_20) to their users.
option(GOVERNOR_ONLY "Find and link the governor component only" OFF)
option(FLIGHT_C "Build the C99 flight example against the flight component only" OFF)
if(FLIGHT_C)
  enable_language(C)
  find_package(ltsg 0.1 REQUIRED COMPONENTS flight)
  add_executable(fly_mission c/fly_mission.c)
  set_target_properties(fly_mission PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                        C_EXTENSIONS OFF)
  target_compile_options(fly_mission PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(fly_mission PRIVATE ltsg::flight)
  return()
endif()
if(GOVERNOR_ONLY)
  find_package(ltsg 0.1 REQUIRED COMPONENTS governor)
else()
  find_package(ltsg 0.1 REQUIRED)
  add_executable(embed_governor embed_governor.cpp)
  target_link_libraries(embed_governor PRIVATE ltsg::ltsg)
endif()
# Flight code: the governor and what it stands on (Eigen only), built from C++ options.
add_executable(governor_only governor_only.cpp)
target_link_libraries(governor_only PRIVATE ltsg::governor)
