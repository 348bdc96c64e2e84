# The benchmark of issue 8 (pipelines/soft/PERFORMANCE.md) and the soft path's
# performance-related correctness tests.
add_executable(bench_soft bench_soft.cpp)
target_link_libraries(bench_soft PRIVATE sb_soft sb_meshes)
if(TARGET sb_vulkan)
  target_link_libraries(bench_soft PRIVATE sb_vulkan)
  target_compile_definitions(bench_soft PRIVATE SB_HAVE_VULKAN=1)
endif()
