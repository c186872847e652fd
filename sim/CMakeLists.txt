file(GLOB SLOSH_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(slosh_sim STATIC ${SLOSH_SIM_SOURCES})
add_library(slosh::sim ALIAS slosh_sim)
target_include_directories(slosh_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_sim PUBLIC Eigen3::Eigen PRIVATE CHOLMOD::CHOLMOD OpenMP::OpenMP_CXX
                      slosh_warnings)
