# One test program per module; every test runs through run.sh (valgrind when CF_VALGRIND).
function(cf_test name)
  cmake_parse_arguments(T "SLOW" "" "" ${ARGN})
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE curvefold GSL::gsl)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  add_test(NAME ${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:${name}>)
  if(T_SLOW)
    set_tests_properties(${name} PROPERTIES LABELS slow)
  else()
    set_tests_properties(${name} PROPERTIES LABELS fast)
  endif()
endfunction()

cf_test(test_annulus)
# the obstacle suite of folding paths (its fast cases; `test_obstacles all` and bench_obstacles: all)
cf_test(test_obstacles SLOW)
if(CF_SANITIZE)
  # instrumented builds run the first case only, on a coarser reference grid (test_path runs the
  # same code under the sanitizers: the suite's other cases add only time)
  target_compile_definitions(test_obstacles PRIVATE CF_OBSTACLES_QUICK)
endif()
cf_test(test_expr)
# libmatheval is the independent oracle of this test only; the library does not link it
pkg_check_modules(MATHEVAL REQUIRED IMPORTED_TARGET libmatheval)
target_link_libraries(test_expr PRIVATE PkgConfig::MATHEVAL)
cf_test(test_surface)
cf_test(test_frames)
cf_test(test_props)
cf_test(test_kinks)
add_test(NAME test_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:curvefold_cli>
         ${PROJECT_SOURCE_DIR}/problems)
set_tests_properties(test_cli PROPERTIES LABELS fast)

if(CF_FUZZ)
  foreach(t fuzz_problem fuzz_expr fuzz_cli)
    add_executable(${t} fuzz/${t}.c)
    target_compile_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${t} PRIVATE curvefold)
  endforeach()
  # the command line: the CLI's own sources with its argument reader as the entry (no main)
  target_sources(fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/src/cli/main.c ${PROJECT_SOURCE_DIR}/src/cli/mpi.c)
  target_compile_definitions(fuzz_cli PRIVATE CF_CLI_FUZZ=1)
  target_link_libraries(fuzz_cli PRIVATE GSL::gsl)
endif()
cf_test(test_crease)
cf_test(test_scan)
add_test(NAME test_scan_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_scan_cli.sh $<TARGET_FILE:curvefold_cli>
         ${PROJECT_SOURCE_DIR}/problems)
set_tests_properties(test_scan_cli PROPERTIES LABELS fast)
cf_test(test_fmt)
cf_test(test_collide)
cf_test(test_design)
cf_test(test_gradient)
cf_test(test_group)
cf_test(test_structure)
cf_test(test_miura)
cf_test(test_validate)
target_compile_definitions(test_collide PRIVATE PROBLEMS="${PROJECT_SOURCE_DIR}/problems")
cf_test(test_path SLOW) # seconds; under valgrind minutes: ASan covers it
cf_test(test_tdesign)
target_compile_definitions(test_tdesign PRIVATE CF_PROBLEMS_DIR="${PROJECT_SOURCE_DIR}/problems")
cf_test(test_kpath SLOW) # seconds of vertex states; under valgrind minutes: ASan covers it
target_compile_definitions(test_kpath PRIVATE CF_PROBLEMS_DIR="${PROJECT_SOURCE_DIR}/problems")
cf_test(test_loops)
cf_test(test_lcell)
target_compile_definitions(test_lcell PRIVATE PROBLEMS="${PROJECT_SOURCE_DIR}/problems")

# the module graph: no upward call or include, no cycle (tests/check_layers.py), and the check
# itself fails on each kind of violation
add_test(NAME test_check_layers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_check_layers.sh ${PROJECT_SOURCE_DIR}
         ${PROJECT_BINARY_DIR})
set_tests_properties(test_check_layers PROPERTIES LABELS fast)
# the docs: every link resolves, every page is reachable from the README, nothing points outside
# the repository (tests/check_docs.py), and the check fails on each of those
add_test(NAME test_check_docs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_check_docs.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(test_check_docs PROPERTIES LABELS fast)
# hostile and careless input through the CLI (tests/test_hostile.sh): exit codes, messages, and
# nothing outside --out changed; also under ASan (make check-sanitize); not under valgrind (its
# hundred runs of the CLI would take minutes there: ASan covers them)
# the 3-D hand-offs read by VTK (python3-vtk9: VTP and OBJ) and the fold npm package (make setup);
# a test of the files, not of memory (test_cli writes them under the sanitizers)
if(NOT CF_SANITIZE AND NOT CF_FUZZ)
  add_test(NAME test_handoffs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_handoffs.py
           $<TARGET_FILE:curvefold_cli> ${PROJECT_SOURCE_DIR}/problems)
  set_tests_properties(test_handoffs PROPERTIES LABELS handoffs
                       ENVIRONMENT "NODE_PATH=${PROJECT_SOURCE_DIR}/.deps/node_modules")
  # every kind of JSON against docs/schema/curvefold.schema.json (python3-jsonschema, make setup)
  add_test(NAME test_schema COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_schema.py
           $<TARGET_FILE:curvefold_cli> ${PROJECT_SOURCE_DIR}/problems ${PROJECT_SOURCE_DIR}/docs/schema/curvefold.schema.json)
  set_tests_properties(test_schema PROPERTIES LABELS handoffs)
endif()
add_test(NAME test_hostile COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_hostile.sh $<TARGET_FILE:curvefold_cli>
         ${PROJECT_SOURCE_DIR}/problems)
set_tests_properties(test_hostile PROPERTIES LABELS hostile)
# the installed tree as users meet it: the example built through pkg-config and find_package,
# shared and static (tests/test_install.sh)
# (not in the sanitizer build: its libraries need the sanitizers' runtime in every program)
if(NOT CF_SANITIZE AND NOT CF_FUZZ)
  # the Python package against the CLI, bit for bit (pytest), and its install (make python)
  add_test(NAME test_python COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_python.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
           $<TARGET_FILE:curvefold_cli>)
  set_tests_properties(test_python PROPERTIES LABELS install)
  add_test(NAME test_install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(test_install PROPERTIES LABELS install)
endif()
# strings reach gnuplot as data (cf_gpq_str): printed back byte for byte, no injection runs
cf_test(test_gnuplot)
# straight crease segments: planar tiles, their energy, closing, the mesh (issue #22)
cf_test(test_straight)
target_compile_definitions(test_straight PRIVATE CF_PROBLEMS_DIR="${PROJECT_SOURCE_DIR}/problems")
# two sheets joined at one crease: closed forms per tile, the four branches, isometry to each sheet (issue #22)
cf_test(test_sheets)
target_compile_definitions(test_sheets PRIVATE CF_PROBLEMS_DIR="${PROJECT_SOURCE_DIR}/problems")
