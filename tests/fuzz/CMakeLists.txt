# Fuzz targets of the readers and the remesher (ESR_BUILD_FUZZERS). With clang they are
# libFuzzer programs: CTest runs each for a fixed number of inputs from a fixed seed, starting
# from the seed corpus here (label `fuzz`), and scripts/fuzz.sh runs them for as long as asked.
# With another compiler they replay the seed corpus only.
# Inputs tried under CTest: a reader takes microseconds, a remesh about a second under ASan on
# a busy machine (fuzz_remesh made 865 in 600 s with both cores loaded by other builds).
set(ESR_FUZZ_READERS_RUNS 50000 CACHE STRING "Inputs fuzz_readers tries under CTest")
set(ESR_FUZZ_REMESH_RUNS 400 CACHE STRING "Inputs fuzz_remesh tries under CTest")
set(ESR_FUZZ_SEED 1 CACHE STRING "libFuzzer's seed under CTest (equal seeds try equal inputs)")
set(runs_fuzz_readers ${ESR_FUZZ_READERS_RUNS})
set(runs_fuzz_remesh ${ESR_FUZZ_REMESH_RUNS})

foreach(target fuzz_readers fuzz_remesh)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_executable(${target} ${target}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} ${target}.cpp replay_main.cpp)
  endif()
  target_link_libraries(${target} PRIVATE esr_test_fixtures)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  # new inputs go to a folder of the build, emptied before each run so that every run tries
  # the same inputs; the committed corpus is only read
  set(found ${CMAKE_CURRENT_BINARY_DIR}/found/${target})
  add_test(NAME ${target}_fresh_corpus COMMAND sh -c "rm -rf '${found}' && mkdir -p '${found}'")
  set_tests_properties(${target}_fresh_corpus PROPERTIES LABELS fuzz FIXTURES_SETUP ${target}_corpus)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_test(NAME ${target} COMMAND ${target} -seed=${ESR_FUZZ_SEED} -runs=${runs_${target}} -timeout=60
                                    -max_len=4096 -print_final_stats=1 ${found} ${corpus})
  else()
    add_test(NAME ${target} COMMAND ${target} ${corpus})
  endif()
  set_tests_properties(${target} PROPERTIES LABELS fuzz TIMEOUT 900 FIXTURES_REQUIRED ${target}_corpus)
endforeach()
