# The benchmark of issue 8 (pipelines/soft/PERFORMANCE.md). Added from tests/soft (and
# harmless if "perf" is also listed in SB_TEST_AREAS).
if(TARGET bench_soft)
  return()
endif()
add_executable(bench_soft bench_soft.cpp)
target_link_libraries(bench_soft PRIVATE sb_soft sb_meshes)
if(TARGET sb_vulkan)
  target_link_libraries(bench_soft PRIVATE sb_vulkan)
  target_compile_definitions(bench_soft PRIVATE SB_HAVE_VULKAN=1)
endif()
