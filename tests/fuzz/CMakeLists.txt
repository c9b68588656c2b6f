# Fuzz targets (libFuzzer) for the two readers of user files: dictionaries
# and field files. In the normal build each target is linked with
# ReplayMain.C instead of libFuzzer, and a ctest (label 'unit') replays its
# seeds and every input the fuzzer once found (regressions/<target>/); the
# fuzzing itself is tests/fuzz/run (clang, -DGEARSPH_FUZZ=ON).

foreach(target DictionaryFuzz FieldFileFuzz)
  if(GEARSPH_FUZZ)
    add_executable(${target} ${target}.C)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} ${target}.C ReplayMain.C)
  endif()
  target_link_libraries(${target} PRIVATE gearSPHParticles)
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${target})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  endif()
  if(NOT GEARSPH_FUZZ)
    add_test(NAME fuzzReplay.${target} COMMAND ${target} ${inputs})
    set_tests_properties(fuzzReplay.${target} PROPERTIES LABELS unit TIMEOUT 120
      ENVIRONMENT "GEARSPH_ETC=${GEARSPH_PROJECT_DIR}/etc")
  endif()
endforeach()
