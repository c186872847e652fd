add_library(slosh_sim STATIC
  amg_preconditioner.cpp
  collision.cpp
  elastic_solid.cpp
  fsi_coupling.cpp
  kernel.cpp
  mps_operators.cpp
  neighbour_grid.cpp
  particle_setup.cpp
  pressure_poisson.cpp
  pressure_solver.cpp
  probe_analysis.cpp
  probe_table.cpp
  probes.cpp
  simulation.cpp
  smagorinsky.cpp
  snapshot.cpp
  solid_implicit.cpp
  solid_self_contact.cpp
  solid_wall_contact.cpp
  tank_motion.cpp)
add_library(slosh::sim ALIAS slosh_sim)
target_include_directories(slosh_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_sim PUBLIC Eigen3::Eigen PRIVATE CHOLMOD::CHOLMOD OpenMP::OpenMP_CXX
                      slosh_warnings)
