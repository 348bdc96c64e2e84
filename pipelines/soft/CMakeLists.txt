# The C software path: C11, depends on nothing but libm and pthreads.
add_library(sb_soft STATIC
  stages.c
  lighting.c
  slerp.c
  raster.c
  soft.c
  interp_names.c)
target_include_directories(sb_soft PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/pipelines)
target_link_libraries(sb_soft PUBLIC m Threads::Threads)
set_target_properties(sb_soft PROPERTIES POSITION_INDEPENDENT_CODE ON)
