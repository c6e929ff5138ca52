add_executable(manikin_sim_tests
  compile_rejects_test.cc
  compile_test.cc
  compile_tree_test.cc
  composite_test.cc
  h_ped50el_test.cc
  contact_test.cc
  dynamics_kernels_test.cc
  dynamics_test.cc
  fe_contact_test.cc
  injury_run_test.cc
  integrate_test.cc
  jntpos_import_test.cc
  motion_test.cc
  restraint_test.cc
  run_test.cc
  summary_test.cc
)
target_link_libraries(manikin_sim_tests PRIVATE manikin::sim GTest::gtest_main)
target_compile_definitions(manikin_sim_tests PRIVATE MANIKIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(manikin_sim_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS sanitize)

# Counts heap allocations in the step: replaces the global operator new, so it is a binary
# of its own (and not run under the sanitizer, whose allocator it would replace).
add_executable(manikin_sim_alloc_tests step_alloc_test.cc)
target_link_libraries(manikin_sim_alloc_tests PRIVATE manikin::sim GTest::gtest_main)
target_compile_definitions(manikin_sim_alloc_tests PRIVATE MANIKIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(manikin_sim_alloc_tests DISCOVERY_MODE PRE_TEST)
