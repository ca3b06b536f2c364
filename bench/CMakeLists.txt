# Benchmarks: built with the project, run by hand (they are not tests).
add_executable(bench_pressure_poisson pressure_poisson.cpp)
target_link_libraries(bench_pressure_poisson PRIVATE granflow granflow_warnings)
