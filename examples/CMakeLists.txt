# Built against the *installed* ltsg package, as a user's project would be: C++ only.
#   cmake -S examples -B b -DCMAKE_PREFIX_PATH=PREFIX                      both examples
#   cmake -S examples -B b -DCMAKE_PREFIX_PATH=PREFIX -DGOVERNOR_ONLY=ON   flight code only:
#     find_package(ltsg COMPONENTS governor) needs Eigen and nothing else
cmake_minimum_required(VERSION 3.22)
project(ltsg_examples LANGUAGES CXX)
# No CMAKE_CXX_STANDARD: the package's targets carry C++20 (cxx_std_20) to their users.
option(GOVERNOR_ONLY "Find and link the governor component only" OFF)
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
