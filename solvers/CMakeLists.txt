# hybrid::solvers — flow integrators with event location (CVODE, Odeint) and
# time-stepping schemes. Depends on hybrid::core, SUNDIALS, Boost headers.
hybrid_add_library(solvers
  SOURCES src/cvode_integrator.cpp
  PUBLIC_DEPS hybrid::core Boost::headers
  PRIVATE_DEPS SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
               SUNDIALS::sunlinsoldense SUNDIALS::sunnonlinsolfixedpoint)
