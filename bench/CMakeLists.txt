# Benchmarks: built with the project, run by hand (they are not tests).
add_executable(bench_pressure_poisson pressure_poisson.cpp)
target_link_libraries(bench_pressure_poisson PRIVATE granflow granflow_warnings)

add_executable(bench_richards richards.cpp)
target_link_libraries(bench_richards PRIVATE granflow granflow_warnings)
target_compile_definitions(bench_richards PRIVATE GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
