find_package(benchmark REQUIRED)
add_executable(bench_kinematics bench_kinematics.cpp)
target_link_libraries(bench_kinematics PRIVATE loadersim::kinematics benchmark::benchmark loadersim_warnings)

add_executable(bench_loop bench_loop.cpp)
target_link_libraries(bench_loop PRIVATE loadersim::sim loadersim::live benchmark::benchmark loadersim_warnings)
