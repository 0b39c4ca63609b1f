# libFuzzer targets (ACSLAM_FUZZ=ON, Clang): libacslam and these sources are compiled with
# -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt); each fuzzer links
# libFuzzer's main. Run them with scripts/fuzz.sh; seeds are in corpus/<target>/.
add_library(acslam_fuzz_alloc OBJECT fuzz_alloc.cpp)
target_compile_features(acslam_fuzz_alloc PRIVATE cxx_std_17)

# Each links the highest layer it includes: the filter step needs the filter alone.
set(fuzz_rawlog_layer evaluation)
set(fuzz_ini_layer evaluation)
set(fuzz_filter_step_layer filter)
foreach(target fuzz_rawlog fuzz_ini fuzz_filter_step)
  add_executable(${target} ${target}.cpp $<TARGET_OBJECTS:acslam_fuzz_alloc>)
  target_link_libraries(${target} PRIVATE acslam::${${target}_layer})
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_compile_definitions(fuzz_ini PRIVATE ACSLAM_FUZZ_INI_DIR="${PROJECT_SOURCE_DIR}/ini")

# Writes the rawlog seeds of corpus/fuzz_rawlog (run once by hand, see its header).
# (MRPT's rawlog classes only, nothing of acslam.)
add_executable(make_rawlog_seeds make_rawlog_seeds.cpp)
target_link_libraries(make_rawlog_seeds PRIVATE mrpt::obs)
