# leash_sim: simulated sources. The RF simulator of the switched 8+1 AoA sensor (propagation from
# geometry; it never uses algorithms/aoa, see DESIGN.md).
leash_add_library(sim
  SOURCES
    src/gaussian_fill.cc
    src/rf_params.cc
    src/rf_simulator.cc
  PUBLIC_DEPS leash::core)
