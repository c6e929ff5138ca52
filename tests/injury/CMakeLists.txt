add_executable(manikin_injury_tests injury_test.cc)
target_link_libraries(manikin_injury_tests PRIVATE manikin::injury GTest::gtest_main)
target_compile_definitions(manikin_injury_tests PRIVATE MANIKIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(manikin_injury_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS sanitize)
