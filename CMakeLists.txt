cmake_minimum_required(VERSION 3.20)
project(curvefold VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(CF_WERROR "Treat warnings as errors" OFF)
option(CF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CF_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(CF_NO_MPI "Build without MPI even when it is installed" OFF)

find_package(PkgConfig REQUIRED)
find_package(GSL 2.7 REQUIRED)
find_package(SUNDIALS 6.4 CONFIG REQUIRED COMPONENTS cvodes)
find_package(NLopt 2.7 CONFIG REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
find_package(ZLIB REQUIRED) # CRC-32 of scan chunks
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
find_package(MPI COMPONENTS C) # optional: curvefold scan across processes

set(CF_WARN -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes
    -Wdouble-promotion -Wformat=2 -Wundef)
# reproducible bits: no fused multiply-add contraction
add_compile_options(${CF_WARN} -ffp-contract=off)
if(CF_WERROR)
  add_compile_options(-Werror)
endif()
if(CF_FUZZ)
  # the library is instrumented for coverage and checked by ASan/UBSan under the fuzzer
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library's layers, bottom to top: each folder calls only the folders above it in this list
# (tests/check_layers.py, run by make check, derives the calls from the objects and enforces it).
set(CF_LAYERS base core orbit scene solve app io)
set(CF_SRC_base  src/base/status.c src/base/fmt.c src/base/clock.c src/base/atomic.c)
set(CF_SRC_core  src/core/expr.c src/core/field.c src/core/crease.c src/core/frame.c src/core/tile.c
                 src/core/energy.c src/core/gradient.c src/core/mesh.c src/core/collide.c)
set(CF_SRC_orbit src/orbit/group.c src/orbit/structure.c src/orbit/miura.c src/orbit/loops.c src/orbit/lcell.c
                 src/orbit/vertex.c)
set(CF_SRC_scene src/scene/problem.c src/scene/param.c src/scene/scene.c)
set(CF_SRC_solve src/solve/nlopt.c src/solve/grid.c)
set(CF_SRC_app   src/app/scan.c src/app/path.c src/app/kpath.c src/app/design.c src/app/tdesign.c)
set(CF_SRC_io    src/io/text.c src/io/plot.c src/io/mesh_out.c src/io/scan_out.c src/io/path_out.c src/io/design_out.c)
set(CF_SOURCES)
foreach(l ${CF_LAYERS})
  list(APPEND CF_SOURCES ${CF_SRC_${l}})
endforeach()
add_library(curvefold ${CF_SOURCES})
target_include_directories(curvefold PUBLIC include PRIVATE src)
target_compile_definitions(curvefold PRIVATE CF_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(curvefold PRIVATE GSL::gsl SUNDIALS::cvodes_shared NLopt::nlopt
  PkgConfig::YAML ZLIB::ZLIB Threads::Threads OpenMP::OpenMP_C PUBLIC m)

add_executable(curvefold_cli src/cli/main.c src/cli/mpi.c)
set_target_properties(curvefold_cli PROPERTIES OUTPUT_NAME curvefold)
target_link_libraries(curvefold_cli PRIVATE curvefold GSL::gsl)
if(MPI_C_FOUND AND NOT CF_NO_MPI)
  target_link_libraries(curvefold_cli PRIVATE MPI::MPI_C)
  target_compile_definitions(curvefold_cli PRIVATE CF_HAVE_MPI=1)
endif()

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
