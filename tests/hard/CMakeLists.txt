# The hard-case suite (issue 6): scenes of meshes/scenes/hard on both backends, the
# stability table, a randomized ea/coverage test, bad input through the CLI.
add_executable(sb_hard_tests
  hard_support.cpp
  test_cases.cpp
  test_stability.cpp
  test_ea_regression.cpp
  test_random.cpp
  test_bad_input.cpp
  ${CMAKE_SOURCE_DIR}/tests/soft/test_support.cpp)
target_link_libraries(sb_hard_tests PRIVATE sb_bench GTest::gtest_main)
target_compile_definitions(sb_hard_tests PRIVATE
  SB_HARD_DIR="${SB_SCENES_DIR}/hard" SB_SHADEBENCH="$<TARGET_FILE:shadebench>")
add_dependencies(sb_hard_tests shadebench)
# Lavapipe only, as tests/vulkan: CI has no GPU.
gtest_discover_tests(sb_hard_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json" TIMEOUT 600)
# The whole suite once more on the portable span kernels (soft picks AVX2 when it can).
add_test(NAME hard.scalar_kernels COMMAND sb_hard_tests)
set_tests_properties(hard.scalar_kernels PROPERTIES TIMEOUT 900 COST 50 ENVIRONMENT
  "SB_SIMD=scalar;VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json")
