# A user's model plugin, built against an installed libhybrid:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build
#   hybridsim --plugin build/libthermostat_plugin.so run thermostat --tspan 0,5
cmake_minimum_required(VERSION 3.25)
project(thermostat_plugin LANGUAGES CXX)
find_package(hybrid 0.1 REQUIRED)
add_library(thermostat_plugin MODULE thermostat_plugin.cpp)
target_link_libraries(thermostat_plugin PRIVATE hybrid::models)
