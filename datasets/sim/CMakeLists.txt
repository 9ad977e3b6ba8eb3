# leash_sim: simulated sources. The RF simulator of the switched 8+1 AoA sensor (propagation from
# geometry; it never uses algorithms/aoa, see DESIGN.md); the world, ray casting, LiDAR and depth cameras.
leash_add_library(sim
  SOURCES
    src/depth_camera.cc
    src/gaussian_fill.cc
    src/lidar.cc
    src/ray_caster.cc
    src/rf_params.cc
    src/rf_simulator.cc
    src/world.cc
  PUBLIC_DEPS leash::core)
