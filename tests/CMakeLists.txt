find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per folder; every test gets its folder as ctest label. The default run is
# `ctest -LE validation`; `ctest -L validation` runs the long studies.
function(slosh_test_folder folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target slosh_${folder}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest_main slosh_warnings)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    SLOSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SLOSH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    SLOSH_BINARY="$<TARGET_FILE:slosh>")
  gtest_discover_tests(${target} PROPERTIES LABELS ${folder} DISCOVERY_TIMEOUT 60)
endfunction()

slosh_test_folder(unit slosh::sim OpenMP::OpenMP_CXX)
slosh_test_folder(physics slosh_app_lib OpenMP::OpenMP_CXX)
slosh_test_folder(validation slosh_app_lib)
slosh_test_folder(app slosh_app_lib)
if(SLOSH_WITH_RENDER)
  slosh_test_folder(render slosh::render)
  # the benchmark drivers (bench/, built with the renderer) are run by tests/app/bench_cli_test
  target_compile_definitions(slosh_app_tests PRIVATE
    SLOSH_PPE_BENCH="$<TARGET_FILE:slosh_ppe_bench>"
    SLOSH_RENDER_BENCH="$<TARGET_FILE:slosh_render_bench>"
    SLOSH_SOLID_BENCH="$<TARGET_FILE:slosh_solid_bench>"
    SLOSH_SPEED_BENCH="$<TARGET_FILE:slosh_speed_bench>")
  add_dependencies(slosh_app_tests slosh_ppe_bench slosh_render_bench slosh_solid_bench
                   slosh_speed_bench)
endif()
