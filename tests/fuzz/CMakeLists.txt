# libFuzzer targets (SLOSH_FUZZ=ON, clang): the scene loader and the checkpoint reader. The
# corpora beside them seed a run: `slosh_fuzz_scene -max_total_time=60 NEW_DIR tests/fuzz/scene_corpus`.
foreach(target scene checkpoint)
  add_executable(slosh_fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(slosh_fuzz_${target} PRIVATE slosh_app_lib)
  target_link_options(slosh_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(slosh_fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endforeach()
