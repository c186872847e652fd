find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per folder, its sources test_*.cpp; every test gets its folder as ctest label.
# The default run is `ctest -LE validation`; `ctest -L validation` runs the long studies.
#   slosh_test_folder(FOLDER SOURCES file.cpp ... LIBS target ...)
function(slosh_test_folder folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  list(TRANSFORM ARG_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/)
  set(target slosh_${folder}_tests)
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest_main slosh_warnings)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    SLOSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SLOSH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    SLOSH_BINARY="$<TARGET_FILE:slosh>")
  gtest_discover_tests(${target} PROPERTIES LABELS ${folder} DISCOVERY_TIMEOUT 60)
endfunction()

slosh_test_folder(unit SOURCES
  test_amg.cpp
  test_collision.cpp
  test_elastic_solid.cpp
  test_fluid_core.cpp
  test_ic_preconditioner.cpp
  test_probe_analysis.cpp
  test_solid_self_contact.cpp
  test_solid_wall_contact.cpp
  LIBS slosh::sim OpenMP::OpenMP_CXX)
slosh_test_folder(physics SOURCES
  test_checkpoint.cpp
  test_coupled_benchmark.cpp
  test_elastic_gate.cpp
  test_fluid_physics.cpp
  test_les_ppe.cpp
  test_solid_physics.cpp
  LIBS slosh_app_lib OpenMP::OpenMP_CXX)
slosh_test_folder(validation SOURCES
  test_coupled_studies.cpp
  test_coupled_validation.cpp
  test_elastic_gate_validation.cpp
  test_fluid_validation.cpp
  test_roof_impact.cpp
  test_spacing_validation.cpp
  LIBS slosh_app_lib OpenMP::OpenMP_CXX)
slosh_test_folder(app SOURCES
  test_bench_cli.cpp
  test_checkpoint.cpp
  test_cli.cpp
  test_compare_sweep.cpp
  test_hostile_input.cpp
  test_html_page.cpp
  test_live_page.cpp
  test_paraview_script.cpp
  test_preview.cpp
  test_render_command.cpp
  test_run_driver.cpp
  test_scene_loader.cpp
  test_scene_study.cpp
  test_thread_policy.cpp
  LIBS slosh_app_lib)
if(SLOSH_WITH_RENDER)
  slosh_test_folder(render SOURCES
    test_colormap.cpp
    test_frame.cpp
    test_overlay.cpp
    test_run_render.cpp
    test_snapshot.cpp
    LIBS slosh::render)
  # the benchmark drivers (bench/, built with the renderer) are run by tests/app/test_bench_cli
  target_compile_definitions(slosh_app_tests PRIVATE
    SLOSH_PPE_BENCH="$<TARGET_FILE:slosh_ppe_bench>"
    SLOSH_RENDER_BENCH="$<TARGET_FILE:slosh_render_bench>"
    SLOSH_SOLID_BENCH="$<TARGET_FILE:slosh_solid_bench>"
    SLOSH_SPEED_BENCH="$<TARGET_FILE:slosh_speed_bench>")
  add_dependencies(slosh_app_tests slosh_ppe_bench slosh_render_bench slosh_solid_bench
                   slosh_speed_bench)
endif()
