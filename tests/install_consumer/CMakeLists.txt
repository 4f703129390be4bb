# A tiny application that uses the installed package (tests/install_consumer/run.sh).
cmake_minimum_required(VERSION 3.20)
project(continuum_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(continuum_planner 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE continuum_planner::continuum_ompl)
