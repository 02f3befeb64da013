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
pkg_check_modules(MATHEVAL REQUIRED IMPORTED_TARGET libmatheval)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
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

add_library(curvefold
  src/status.c src/expr.c src/field.c src/crease.c src/frame.c src/tile.c src/energy.c
  src/problem.c src/param.c src/scan.c src/path.c src/design.c src/gradient.c src/group.c src/structure.c src/miura.c src/loops.c src/lcell.c src/tdesign.c src/collide.c src/fmt.c src/output.c src/grid.c src/kpath.c)
target_include_directories(curvefold PUBLIC include PRIVATE src)
target_compile_definitions(curvefold PRIVATE CF_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(curvefold PRIVATE GSL::gsl SUNDIALS::cvodes_shared NLopt::nlopt
  PkgConfig::YAML Threads::Threads OpenMP::OpenMP_C PUBLIC m)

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
