# One executable per folder that holds <folder-name>.C, built from every .C
# in the folder (the main's file and the parts it is written with: a
# scratch .C left there is linked in too).
function(gearsph_application folder)
  get_filename_component(name ${folder} NAME)
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/${name}.C)
  if(EXISTS ${source})
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.C)
    add_executable(${name} ${sources})
    target_link_libraries(${name} PRIVATE ${ARGN})
  endif()
endfunction()

gearsph_application(solvers/gearSPHFoam gearSPHFunctionObjects)
gearsph_application(utilities/preProcessing/particleGen gearSPHSph gearSPHGeometry)
gearsph_application(utilities/postProcessing/postGearTemp gearSPHSph)
gearsph_application(utilities/postProcessing/particlesToVTK gearSPHParticles)
gearsph_application(utilities/miscellaneous/foamSetEntry gearSPHCase)
