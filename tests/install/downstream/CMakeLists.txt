# A project outside forcesync that uses its installed package, as a user's would.
cmake_minimum_required(VERSION 3.25)
project(forcesync_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(forcesync REQUIRED)
add_executable(downstream main.cc)
target_link_libraries(downstream PRIVATE forcesync::rigs forcesync::hardware_epos2)
