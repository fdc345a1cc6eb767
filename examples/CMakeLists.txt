# Built against the *installed* ltsg package, as a user's project would be.
cmake_minimum_required(VERSION 3.22)
project(ltsg_examples LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(ltsg 0.1 REQUIRED)
add_executable(embed_governor embed_governor.cpp)
target_link_libraries(embed_governor PRIVATE ltsg::ltsg)
# Flight code: the governor and what it stands on (Eigen only), built from C++ options.
add_executable(governor_only governor_only.cpp)
target_link_libraries(governor_only PRIVATE ltsg::governor)
