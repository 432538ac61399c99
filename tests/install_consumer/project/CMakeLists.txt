# An outside project using an installed libhybrid.
cmake_minimum_required(VERSION 3.25)
project(hybrid_consumer LANGUAGES CXX)
find_package(hybrid 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hybrid::core hybrid::solvers hybrid::models hybrid::verification)
