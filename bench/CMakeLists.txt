# Benchmarks: dem-bench (whole engine, JSON) and the Google Benchmark of the kernels.
add_executable(dem-bench dem_bench.cpp)
target_link_libraries(dem-bench PRIVATE creepdem::dem creepdem::study CLI11::CLI11)
creepdem_set_warnings(dem-bench)

add_executable(kernel-bench kernel_bench.cpp)
target_link_libraries(kernel-bench PRIVATE creepdem::dem benchmark::benchmark)
creepdem_set_warnings(kernel-bench)
