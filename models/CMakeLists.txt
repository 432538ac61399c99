# hybrid::models — model structs and the catalogue by name. Depends on
# hybrid::core only (never on solvers).
add_library(hybrid_models
  src/registry.cpp)
add_library(hybrid::models ALIAS hybrid_models)
set_target_properties(hybrid_models PROPERTIES EXPORT_NAME models OUTPUT_NAME hybrid_models)
target_include_directories(hybrid_models PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hybrid_models PUBLIC hybrid::core)
install(TARGETS hybrid_models EXPORT hybridTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
