# Building the API examples against an installed mfrod with its CMake package:
#   cmake -S examples/api -B build-example -DCMAKE_PREFIX_PATH=/usr/local && cmake --build build-example
# catenary links libmfrod.so (mfrod::mfrod), catenary_static libmfrod.a (mfrod::mfrod_static).
cmake_minimum_required(VERSION 3.16)
project(mfrod_api_examples LANGUAGES C)

find_package(mfrod 0.1 REQUIRED CONFIG)

add_executable(catenary catenary.c)
target_link_libraries(catenary PRIVATE mfrod::mfrod)

add_executable(catenary_static catenary.c)
target_link_libraries(catenary_static PRIVATE mfrod::mfrod_static)
