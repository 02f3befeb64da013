add_executable(bench_energy bench_energy.c)
target_link_libraries(bench_energy PRIVATE curvefold GSL::gsl)
add_executable(bench_scan bench_scan.c)
target_link_libraries(bench_scan PRIVATE curvefold GSL::gsl)
