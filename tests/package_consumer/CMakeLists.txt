# A program outside the project that uses the installed package axo: proves that
# find_package(axo) finds the headers, the libraries (axo::ident, axo::models) and what they link.
cmake_minimum_required(VERSION 3.25)
project(axo-package-consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(axo 0.1 REQUIRED)
add_executable(package_consumer package_consumer.cpp)
target_link_libraries(package_consumer PRIVATE axo::ident axo::models)
