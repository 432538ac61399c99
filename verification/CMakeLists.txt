# hybrid::verification — numerical checks on solutions and certificates.
# Depends on hybrid::core only.
hybrid_add_library(verification SOURCES src/arc_invariants.cpp PUBLIC_DEPS hybrid::core)
