add_library(slosh_sim_fluid STATIC
  amg_preconditioner.cpp
  collision.cpp
  ic_preconditioner.cpp
  mps_operators.cpp
  pcg.cpp
  pressure_poisson.cpp
  pressure_solver.cpp
  smagorinsky.cpp)
target_link_libraries(slosh_sim_fluid PUBLIC slosh_sim_core slosh_sim_io
                      PRIVATE CHOLMOD::CHOLMOD OpenMP::OpenMP_CXX slosh_warnings)
