# A client of the installed manikin package, built with its own flags (tests/client/client_test.sh
# gives it none beyond the build type): it must not need the libraries' -march=native.
cmake_minimum_required(VERSION 3.25)
project(manikin_client LANGUAGES C CXX)  # C: the package's HDF5 dependency is found with FindHDF5

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(manikin REQUIRED)
add_executable(manikin_client client.cc)
target_link_libraries(manikin_client PRIVATE manikin::sim)
