# hybrid::models — model structs and the catalogue by name. Depends on
# hybrid::core only (never on solvers).
hybrid_add_library(models SOURCES src/registry.cpp PUBLIC_DEPS hybrid::core)
