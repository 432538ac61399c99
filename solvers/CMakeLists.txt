# hybrid::solvers — flow integrators with event location (CVODE, Odeint) and
# time-stepping schemes. Depends on hybrid::core, SUNDIALS, Boost headers.
# Every .cpp under src/ belongs to the library (CONFIGURE_DEPENDS re-globs on build).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
hybrid_add_library(solvers
  SOURCES ${sources}
  PUBLIC_DEPS hybrid::core Boost::headers
  PRIVATE_DEPS SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
               SUNDIALS::sunlinsoldense SUNDIALS::sunnonlinsolfixedpoint)
