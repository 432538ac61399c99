# hybrid::verification — numerical checks on solutions and certificates.
# Depends on hybrid::core (and Boost headers privately).
# Every .cpp under src/ belongs to the library (CONFIGURE_DEPENDS re-globs on build).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# Boost.Interval (header-only) for the region proofs, inside the library only.
hybrid_add_library(verification SOURCES ${sources} PUBLIC_DEPS hybrid::core PRIVATE_DEPS Boost::headers)
