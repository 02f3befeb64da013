# A project that uses an installed curvefold through its CMake package:
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=/usr/local [-DUSE_STATIC=ON]
#   cmake --build build-example && build-example/energy_demo problems/annulus.yaml
cmake_minimum_required(VERSION 3.20)
project(curvefold_example LANGUAGES C)
find_package(curvefold 0.1 REQUIRED)
option(USE_STATIC "link the static library (its dependencies come with it)" OFF)
add_executable(energy_demo energy_demo.c)
if(USE_STATIC)
  target_link_libraries(energy_demo PRIVATE curvefold::curvefold_static)
else()
  target_link_libraries(energy_demo PRIVATE curvefold::curvefold)
endif()
