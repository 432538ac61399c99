# The hybridsim program (CLI11 and nlohmann/json are found at the top level).

# toml++ (Debian: libtomlplusplus-dev, a compiled library): `run --config FILE.toml`.
find_package(tomlplusplus 3 REQUIRED)

# Every hybridsim/*.cpp but main.cpp is part of the command library (the
# tests call hybridsim_main in-process); CONFIGURE_DEPENDS re-globs.
file(GLOB hybridsim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hybridsim/*.cpp)
list(REMOVE_ITEM hybridsim_sources ${CMAKE_CURRENT_SOURCE_DIR}/hybridsim/main.cpp)
add_library(hybridsim_cli STATIC ${hybridsim_sources})
target_include_directories(hybridsim_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hybridsim_cli PUBLIC hybrid::models hybrid::solvers hybrid::verification CLI11::CLI11
                      nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_link_libraries(hybridsim_cli PRIVATE tomlplusplus::tomlplusplus)

# The plot script: found next to an installed hybridsim (../share/hybrid),
# else at its source path (a build-time definition, never committed).
target_compile_definitions(hybridsim_cli PRIVATE HYBRID_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot/hybrid_plot.py")
install(FILES plot/hybrid_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/hybrid)

add_executable(hybridsim hybridsim/main.cpp)
target_link_libraries(hybridsim PRIVATE hybridsim_cli)
install(TARGETS hybridsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
