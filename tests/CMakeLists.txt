find_package(GTest REQUIRED)
include(GoogleTest)

# Every library that exists so far (a concern not yet written has none).
set(gearsph_libraries)
foreach(lib gearSPHDictionary gearSPHCase gearSPHParticles gearSPHGeometry
            gearSPHSph gearSPHFunctionObjects)
  if(TARGET ${lib})
    list(APPEND gearsph_libraries ${lib})
  endif()
endforeach()

# Unit tests: tests/unit/<Name>Test.C, one executable each, label 'unit'.
file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*Test.C)
foreach(source ${unit_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${gearsph_libraries} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    GEARSPH_PROJECT_DIR="${GEARSPH_PROJECT_DIR}"
    GEARSPH_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  # TIMEOUT ends a test that hangs (a wait for a solver's event that never
  # comes); no test bounds its own wall time. The longest takes under a
  # minute on two cores, a few in a slow spell of the VM.
  gtest_discover_tests(${name} PROPERTIES LABELS unit TIMEOUT 300
    ENVIRONMENT "GEARSPH_ETC=${GEARSPH_PROJECT_DIR}/etc")
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/validation/CMakeLists.txt)
  add_subdirectory(validation)
endif()

add_subdirectory(fuzz)

# Ctrl-C on ./Allrun: the whole process group gets SIGINT (label unit).
add_test(NAME signals.allrunInterrupt
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/signals/allrunInterrupt ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(signals.allrunInterrupt PROPERTIES LABELS unit TIMEOUT 120)

# etc/RunFunctions: cloneCase through links, failing steps, Ctrl-C in a loop.
add_test(NAME signals.runFunctions
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/signals/runFunctions ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(signals.runFunctions PROPERTIES LABELS unit TIMEOUT 60)
