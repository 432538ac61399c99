# hybrid::solvers — flow integrators with event location (CVODE, Odeint) and
# time-stepping schemes. Depends on hybrid::core, SUNDIALS, Boost headers.
add_library(hybrid_solvers
  src/cvode_integrator.cpp)
add_library(hybrid::solvers ALIAS hybrid_solvers)
set_target_properties(hybrid_solvers PROPERTIES EXPORT_NAME solvers OUTPUT_NAME hybrid_solvers)
target_include_directories(hybrid_solvers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hybrid_solvers PUBLIC hybrid::core Boost::headers
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
          SUNDIALS::sunlinsoldense SUNDIALS::sunnonlinsolfixedpoint)
install(TARGETS hybrid_solvers EXPORT hybridTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
