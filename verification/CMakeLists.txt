# hybrid::verification — numerical checks on solutions and certificates.
# Depends on hybrid::core only.
add_library(hybrid_verification
  src/arc_invariants.cpp)
add_library(hybrid::verification ALIAS hybrid_verification)
set_target_properties(hybrid_verification PROPERTIES EXPORT_NAME verification OUTPUT_NAME hybrid_verification)
target_include_directories(hybrid_verification PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hybrid_verification PUBLIC hybrid::core)
install(TARGETS hybrid_verification EXPORT hybridTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
