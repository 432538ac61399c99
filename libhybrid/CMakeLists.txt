# hybrid::core — the engine. Depends on Eigen only.
# Every .cpp under src/ belongs to the library (CONFIGURE_DEPENDS re-globs on build).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
hybrid_add_library(core
  SOURCES ${sources}
  PUBLIC_DEPS Eigen3::Eigen)
