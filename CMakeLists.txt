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
find_package(ZLIB REQUIRED) # CRC-32 of scan chunks, compressed binary VTK (src/base/zip.c)
pkg_check_modules(NETCDF REQUIRED IMPORTED_TARGET netcdf) # scan.nc (src/io/netcdf_out.c)
# NetCDF-4's own HDF5 (Debian: the serial one), asked where scan.nc's variables lie (src/io/netcdf_out.c)
pkg_search_module(HDF5 REQUIRED IMPORTED_TARGET hdf5-serial hdf5)
# the text of the scan's heat maps, drawn in process (src/io/raster.c)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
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
  # -O1: the sanitizers' recommended level (a Debug -O0 build ran the path tests 7x slower than -O2:
  # 13 minutes of CI); the checks are the same, the frames stay (-fno-omit-frame-pointer)
  add_compile_options(-O1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library's layers, bottom to top: each folder calls only the folders above it in this list
# (tests/check_layers.py, run by make check, derives the calls from the objects and enforces it).
set(CF_LAYERS base core orbit scene solve app io embed)
set(CF_SRC_base  src/base/status.c src/base/fmt.c src/base/clock.c src/base/atomic.c src/base/zip.c)
set(CF_SRC_core  src/core/expr.c src/core/field.c src/core/crease.c src/core/frame.c src/core/tile.c
                 src/core/energy.c src/core/gradient.c src/core/mesh.c src/core/collide.c)
set(CF_SRC_orbit src/orbit/group.c src/orbit/structure.c src/orbit/miura.c src/orbit/loops.c src/orbit/lcell.c
                 src/orbit/vertex.c)
set(CF_SRC_scene src/scene/problem.c src/scene/param.c src/scene/scene.c)
set(CF_SRC_solve src/solve/nlopt.c src/solve/grid.c src/solve/roadmap.c)
set(CF_SRC_app   src/app/scan.c src/app/path.c src/app/kpath.c src/app/design.c src/app/design_opts.c src/app/tdesign.c)
set(CF_SRC_io    src/io/text.c src/io/plot.c src/io/mesh_out.c src/io/scan_out.c src/io/path_out.c src/io/design_out.c
                 src/io/energy_out.c src/io/netcdf_out.c src/io/raster.c)
set(CF_SRC_embed src/embed/embed.c)
set(CF_SOURCES)
foreach(l ${CF_LAYERS})
  list(APPEND CF_SOURCES ${CF_SRC_${l}})
endforeach()
# The sources are compiled once (position independent) for both libraries: the static one (the
# CLI, tests and benchmarks link it: they may use internal functions) and the shared one (SONAME
# libcurvefold.so.0; it exports only the functions the public headers declare).
add_library(curvefold_objects OBJECT ${CF_SOURCES})
set_target_properties(curvefold_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(curvefold_objects PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> PRIVATE src)
target_compile_definitions(curvefold_objects PRIVATE CF_VERSION_STRING="${PROJECT_VERSION}")
set(CF_DEPS GSL::gsl SUNDIALS::cvodes_shared NLopt::nlopt PkgConfig::YAML PkgConfig::NETCDF PkgConfig::HDF5 PkgConfig::FREETYPE ZLIB::ZLIB Threads::Threads OpenMP::OpenMP_C)
target_link_libraries(curvefold_objects PRIVATE ${CF_DEPS})
# The validation's loops (the structure check's chords, the flat-overlap and crossing tests: issue
# #21) at -O3 in the optimized builds: RelWithDebInfo's -O2 ran them 15-20% slower (docs/SPEED.md).
# The same results: no fast-math (IEEE operations, which the vectorizer does not reorder) and no
# contraction (-ffp-contract=off above).  Not in the sanitizer and fuzzer builds (their -O1).
if(NOT CF_SANITIZE AND NOT CF_FUZZ)
  set_source_files_properties(src/core/collide.c src/orbit/structure.c src/io/raster.c src/io/scan_out.c PROPERTIES
                              COMPILE_OPTIONS "$<$<CONFIG:Release,RelWithDebInfo>:-O3>")
endif()

add_library(curvefold STATIC $<TARGET_OBJECTS:curvefold_objects>)
target_include_directories(curvefold PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:include>)
target_link_libraries(curvefold PRIVATE ${CF_DEPS} PUBLIC m)
set_target_properties(curvefold PROPERTIES EXPORT_NAME curvefold_static)

# the exported symbols: every cf_ function the public headers declare (a linker version script
# made from the headers, so that it cannot drift from them; tests/test_install.sh checks the .so)
file(GLOB CF_PUBLIC_HEADERS ${PROJECT_SOURCE_DIR}/include/curvefold/*.h)
set(CF_EXPORTS "")
foreach(h ${CF_PUBLIC_HEADERS})
  file(READ ${h} txt)
  string(REGEX MATCHALL "\n[A-Za-z][A-Za-z0-9_ *]*[ *]cf_[A-Za-z0-9_]+ *[(]" decls "${txt}")
  foreach(dcl ${decls})
    string(REGEX REPLACE ".*[ *](cf_[A-Za-z0-9_]+) *[(]$" "\\1" name "${dcl}")
    list(APPEND CF_EXPORTS ${name})
  endforeach()
endforeach()
list(REMOVE_DUPLICATES CF_EXPORTS)
list(SORT CF_EXPORTS)
string(JOIN ";\n    " CF_EXPORT_LINES ${CF_EXPORTS})
file(WRITE ${PROJECT_BINARY_DIR}/curvefold.map "CURVEFOLD_0 {\n  global:\n    ${CF_EXPORT_LINES};\n  local: *;\n};\n")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CF_PUBLIC_HEADERS})

add_library(curvefold_shared SHARED $<TARGET_OBJECTS:curvefold_objects>)
target_include_directories(curvefold_shared PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                   $<INSTALL_INTERFACE:include>)
target_link_libraries(curvefold_shared PRIVATE ${CF_DEPS} PUBLIC m)
target_link_options(curvefold_shared PRIVATE -Wl,--version-script=${PROJECT_BINARY_DIR}/curvefold.map -Wl,--no-undefined)
set_target_properties(curvefold_shared PROPERTIES OUTPUT_NAME curvefold VERSION ${PROJECT_VERSION} SOVERSION 0
                                                  EXPORT_NAME curvefold LINK_DEPENDS ${PROJECT_BINARY_DIR}/curvefold.map)

add_executable(curvefold_cli src/cli/main.c src/cli/mpi.c)
set_target_properties(curvefold_cli PROPERTIES OUTPUT_NAME curvefold)
target_link_libraries(curvefold_cli PRIVATE curvefold GSL::gsl)
if(MPI_C_FOUND AND NOT CF_NO_MPI)
  target_link_libraries(curvefold_cli PRIVATE MPI::MPI_C)
  target_compile_definitions(curvefold_cli PRIVATE CF_HAVE_MPI=1)
endif()

# ---------------------------------------------------------------- install
# make install / cmake --install: both libraries, the headers, the CLI and its man page,
# curvefold.pc and the CMake package curvefold (targets curvefold::curvefold, the shared library,
# and curvefold::curvefold_static, which brings its dependencies through find_dependency)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS curvefold curvefold_shared EXPORT curvefoldTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS curvefold_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/curvefold.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/curvefold DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES docs/curvefold.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
file(RELATIVE_PATH CF_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(cmake/curvefold.pc.in ${PROJECT_BINARY_DIR}/curvefold.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/curvefold.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(EXPORT curvefoldTargets NAMESPACE curvefold:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/curvefold)
configure_package_config_file(cmake/curvefoldConfig.cmake.in ${PROJECT_BINARY_DIR}/curvefoldConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/curvefold)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/curvefoldConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/curvefoldConfig.cmake ${PROJECT_BINARY_DIR}/curvefoldConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/curvefold)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
