# Differential tests against a float64 model of the contract (issues 16, 17): model.cpp
# and gen.cpp share no code with pipelines/.
add_library(sb_diff_model STATIC model.cpp gen.cpp)
target_link_libraries(sb_diff_model PUBLIC sb_meshes)
target_include_directories(sb_diff_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(sb_diff_tests test_soft_diff.cpp)
target_link_libraries(sb_diff_tests PRIVATE sb_diff_model sb_soft GTest::gtest_main Threads::Threads)
# By default 2^21 random triangles and 5,000 scenes (README.md: the times). Under the
# sanitizers (several times slower) 2^18 triangles and a quarter of the scenes.
if(SB_SANITIZE)
  set(sb_diff_env "SB_DIFF_TRIANGLES=262144;SB_DIFF_SOFT_SCENES=1250")
else()
  set(sb_diff_env "")
endif()
gtest_discover_tests(sb_diff_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 COST 60 ENVIRONMENT "${sb_diff_env}")
# The portable span kernels too, on a quarter of the cases (2^19 triangles, 1,250 scenes):
# the model, the generator and the setup in double are the ones the AVX2 run checks; what
# differs is the kernels, and the range bins the test requires hold thousands of drawn
# cases each at this count (README.md).
add_test(NAME diff.scalar_kernels COMMAND sb_diff_tests)
set_tests_properties(diff.scalar_kernels PROPERTIES TIMEOUT 600
  ENVIRONMENT "SB_SIMD=scalar;SB_DIFF_TRIANGLES=524288;SB_DIFF_SOFT_SCENES=1250" COST 20)

# The same model against lavapipe (issue 17), at the cross-backend tolerance: 300 random
# scenes of the seven categories and 300 random triangles, about two minutes on the 2-core
# build machine (the 3,000-scene log is in pipelines/vulkan/README.md). Labelled vulkan:
# the sanitizer build skips it (lavapipe's JIT is not instrumented). The validation run
# takes a tenth of the cases.
if(TARGET sb_vulkan)
  add_executable(sb_diff_vk_tests test_lavapipe_diff.cpp)
  target_link_libraries(sb_diff_vk_tests PRIVATE sb_diff_model sb_vulkan GTest::gtest_main)
  set(sb_lvp VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json)
  add_test(NAME diff.lavapipe COMMAND sb_diff_vk_tests)
  set_tests_properties(diff.lavapipe PROPERTIES TIMEOUT 900 LABELS vulkan
    ENVIRONMENT "${sb_lvp};SB_DIFF_SCENES=300;SB_DIFF_VK_TRIANGLES=300" COST 220)
  add_test(NAME diff.lavapipe.validation COMMAND sb_diff_vk_tests)
  set_tests_properties(diff.lavapipe.validation PROPERTIES TIMEOUT 900 LABELS vulkan
    ENVIRONMENT "${sb_lvp};SB_VK_VALIDATION=1;SB_DIFF_SCENES=35;SB_DIFF_VK_TRIANGLES=30" COST 20)
endif()

# The project's test vectors for taylor and quadratic (issue 13) come from the model:
# `sb_diff_vectors write tests/vectors/project` makes them, diff.project_vectors checks that
# the committed files are still the model's.
add_executable(sb_diff_vectors make_vectors.cpp)
target_link_libraries(sb_diff_vectors PRIVATE sb_diff_model)
add_test(NAME diff.project_vectors COMMAND sb_diff_vectors check ${CMAKE_SOURCE_DIR}/tests/vectors/project)
