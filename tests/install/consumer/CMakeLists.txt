# A downstream project using an installed halfcar: only the solver core, no JSON.
cmake_minimum_required(VERSION 3.25)
project(halfcar_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(halfcar 0.2 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE halfcar::solver)
