# hybrid::core — the engine. Depends on Eigen only.
add_library(hybrid_core
  src/hybrid_arc.cpp
  src/simulate_engine.cpp
  src/simulation_options.cpp
  src/state_set.cpp)
add_library(hybrid::core ALIAS hybrid_core)
set_target_properties(hybrid_core PROPERTIES EXPORT_NAME core OUTPUT_NAME hybrid_core)
target_compile_features(hybrid_core PUBLIC cxx_std_20)
target_include_directories(hybrid_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hybrid_core PUBLIC Eigen3::Eigen)
install(TARGETS hybrid_core EXPORT hybridTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
