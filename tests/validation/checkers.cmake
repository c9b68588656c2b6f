# The validation checkers (tests/validation/check*.C): each tutorial under
# tutorials/validation runs its own from its Allrun, so they are built with
# the applications, tests or not (the top-level CMakeLists.txt includes
# this before tests/).
file(GLOB checkers CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/check*.C)
foreach(source ${checkers})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE gearSPHSph)
  target_compile_definitions(${name} PRIVATE
    GEARSPH_PROJECT_DIR="${GEARSPH_PROJECT_DIR}")
endforeach()
