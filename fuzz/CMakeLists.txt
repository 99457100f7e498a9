# The libFuzzer program (clang only): cmake -DDAQM_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14.
# Run: DAQM_FUZZ_HARNESS=obj build-fuzz/fuzz/daqm_fuzz -max_total_time=60 fuzz/corpus/obj
# (doc/fuzzing.md; .ci/fuzz runs every harness).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DAQM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()
add_executable(daqm_fuzz fuzz_main.cpp)
find_package(nlohmann_json 3 REQUIRED)  # gltf_io.h
target_link_libraries(daqm_fuzz PRIVATE Deformation_aware_quad_meshing nlohmann_json::nlohmann_json)
target_compile_options(daqm_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -g)
target_link_options(daqm_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
