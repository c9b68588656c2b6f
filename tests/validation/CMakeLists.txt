# Validation: each case of tutorials/validation/<case> runs at a coarse
# resolution (runValidation copies it into the build tree and runs its
# Allrun), then its checker compares with the reference and asserts the
# bound of docs/validation.md, printing the error next to the bound.

# The checkers are built with the applications (checkers.cmake).

# gearsph_validation(NAME CASE CHECKER LABEL TIMEOUT [foamSetEntry edits...]),
# CASE relative to tutorials/.
function(gearsph_validation name case checker label timeout)
  add_test(NAME ${label}.${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/runValidation
            ${GEARSPH_PROJECT_DIR}/tutorials/${case}
            ${CMAKE_BINARY_DIR}/validation/${name}
            $<TARGET_FILE:${checker}> ${ARGN})
  set_tests_properties(${label}.${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout}
    ENVIRONMENT "GEARSPH=${GEARSPH_PROJECT_DIR};PATH=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}:$ENV{PATH};OMP_NUM_THREADS=1")
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/cases.cmake)
