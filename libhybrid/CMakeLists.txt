# hybrid::core — the engine. Depends on Eigen only.
hybrid_add_library(core
  SOURCES src/hybrid_arc.cpp src/simulate_engine.cpp src/simulation_options.cpp src/state_set.cpp
  PUBLIC_DEPS Eigen3::Eigen)
