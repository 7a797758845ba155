# A program outside the project that uses the installed runtime: proves that
# find_package(axo_runtime) finds the headers, the libraries and their dependencies.
cmake_minimum_required(VERSION 3.25)
project(axo-runtime-consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(axo_runtime 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE axo::arm)
