# hybrid::models — model structs and the catalogue by name. Depends on
# hybrid::core only (never on solvers).
# Every .cpp under src/ belongs to the library (CONFIGURE_DEPENDS re-globs on build).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
hybrid_add_library(models SOURCES ${sources} PUBLIC_DEPS hybrid::core)
