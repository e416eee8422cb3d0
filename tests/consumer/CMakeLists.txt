# A separate project that uses loadersim only through find_package, as an embedding user would.
cmake_minimum_required(VERSION 3.18)
project(loadersim_consumer LANGUAGES CXX)
find_package(loadersim 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE loadersim::kinematics)
