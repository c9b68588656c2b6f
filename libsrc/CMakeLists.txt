# One static library per concern; a folder's name is its concern.
function(gearsph_library name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.C)
  if(NOT sources)  # a concern not written yet
    return()
  endif()
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARGN})
endfunction()

gearsph_library(gearSPHDictionary dictionary Boost::boost Eigen3::Eigen)
target_compile_definitions(gearSPHDictionary PRIVATE
  GEARSPH_DEFAULT_ETC="${GEARSPH_PROJECT_DIR}/etc")
gearsph_library(gearSPHCase case gearSPHDictionary Boost::program_options)
gearsph_library(gearSPHParticles particles gearSPHCase Eigen3::Eigen OpenMP::OpenMP_CXX)
gearsph_library(gearSPHGeometry geometry gearSPHDictionary Eigen3::Eigen)
gearsph_library(gearSPHSph sph gearSPHParticles gearSPHGeometry OpenMP::OpenMP_CXX)
gearsph_library(gearSPHFunctionObjects functionObjects gearSPHSph)
