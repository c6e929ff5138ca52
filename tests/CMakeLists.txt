# Tests mirror the sources (STYLE.md §14). Everything labelled `sanitize` also runs in the
# AddressSanitizer/UndefinedBehaviorSanitizer build of `make test`.
include(GoogleTest)

add_executable(manikin_core_tests
  core/assert_test.cc
  core/assert_enabled_test.cc
  core/characteristic_test.cc
  core/check_test.cc
  core/bad_decks_test.cc
  core/deck_index_test.cc
  core/deck_reader_test.cc
  core/control_file_test.cc
  core/deck_writer_test.cc
  core/expression_test.cc
  core/function_test.cc
  core/geometry_test.cc
  core/jntpos_test.cc
  core/joint_types_test.cc
  core/kinematics_file_test.cc
  core/models_test.cc
  core/mutation_test.cc
  core/number_test.cc
  core/rotation_test.cc
  core/schema_test.cc
  core/table_test.cc
  core/time_history_test.cc
)
target_link_libraries(manikin_core_tests PRIVATE manikin::core GTest::gtest_main)
target_link_libraries(manikin_core_tests PRIVATE HDF5::HDF5)  # kinematics_file_test writes malformed files
target_compile_definitions(manikin_core_tests PRIVATE
  MANIKIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(manikin_core_tests
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS sanitize)

# Tool tests run the executables and assert exit codes and stderr text.
add_test(NAME tool.manikin_check
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/manikin_check_test.sh
          $<TARGET_FILE:manikin-check> ${PROJECT_SOURCE_DIR})
set_tests_properties(tool.manikin_check PROPERTIES LABELS "tools;sanitize")
# What manikin-check accepts, manikin-sim runs: both tools on every corpus and model deck.
add_test(NAME tool.check_sim_agree
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_sim_agree_test.sh
          $<TARGET_FILE:manikin-check> $<TARGET_FILE:manikin-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(tool.check_sim_agree PROPERTIES LABELS "tools;sanitize")
add_test(NAME tool.manikin_sim
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/manikin_sim_test.sh
          $<TARGET_FILE:manikin-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(tool.manikin_sim PROPERTIES LABELS "tools;sanitize")
add_test(NAME tool.manikin_injury
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/manikin_injury_test.sh
          $<TARGET_FILE:manikin-injury> $<TARGET_FILE:manikin-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(tool.manikin_injury PROPERTIES LABELS "tools;sanitize")
add_test(NAME tool.manikin_injury_links_no_solver
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/injury_links_no_solver_test.sh
          $<TARGET_FILE:manikin-injury> $<TARGET_FILE:manikin-sim>)
set_tests_properties(tool.manikin_injury_links_no_solver PROPERTIES LABELS "tools")
add_test(NAME tool.manikin_render
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/manikin_render_test.sh
          $<TARGET_FILE:manikin-render> $<TARGET_FILE:manikin-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(tool.manikin_render PROPERTIES LABELS "tools;render")
add_test(NAME tool.manikin_jntpos
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/manikin_jntpos_test.sh
          $<TARGET_FILE:manikin-jntpos> $<TARGET_FILE:manikin-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(tool.manikin_jntpos PROPERTIES LABELS "tools;sanitize")
add_test(NAME tool.manikin_scale
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/manikin_scale_test.sh
          $<TARGET_FILE:manikin-scale> $<TARGET_FILE:manikin-check> ${PROJECT_SOURCE_DIR})
set_tests_properties(tool.manikin_scale PROPERTIES LABELS "tools;sanitize")

# Solver tests (tests/sim/), scaling (tests/scale/), filters and injury criteria (tests/injury/).
add_subdirectory(sim)
add_subdirectory(scale)
add_subdirectory(injury)
# Renderer tests (tests/render/).
add_subdirectory(render)

# The model generators: mass properties and that the committed decks are what they write.
find_program(MANIKIN_PYTHON3 python3 REQUIRED)
add_test(NAME model.h_ped50el.generator
  COMMAND ${MANIKIN_PYTHON3} ${PROJECT_SOURCE_DIR}/models/h_ped50el/test_make_model.py)
set_tests_properties(model.h_ped50el.generator PROPERTIES LABELS "models")
add_test(NAME model.e_ped50el.generator
  COMMAND ${MANIKIN_PYTHON3} ${PROJECT_SOURCE_DIR}/models/e_ped50el/make_example.py --check)
set_tests_properties(model.e_ped50el.generator PROPERTIES LABELS "models")
# The example run (about 1.5 s in Release; not in the sanitizer suite).
add_test(NAME model.e_ped50el.run
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/models/e_ped50el_run_test.sh
          $<TARGET_FILE:manikin-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(model.e_ped50el.run PROPERTIES LABELS "models;regression")
# The scaled pedestrians: regenerated and compared, Table 5.1 reached, each runs the impact
# (about 8 s in Release; not in the sanitizer suite).
add_test(NAME model.pedestrian_family
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/models/pedestrian_family_test.sh
          $<TARGET_FILE:manikin-scale> $<TARGET_FILE:manikin-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(model.pedestrian_family PROPERTIES LABELS "models;regression")
# The settling workflow: settle, import, the whole impact from the settled posture, its values
# pinned (tests/models/e_ped50el_pins.sh; about 10 s in Release on an idle machine).
add_test(NAME model.e_ped50el.settling
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/models/settling_test.sh
          $<TARGET_FILE:manikin-sim> $<TARGET_FILE:manikin-jntpos> ${PROJECT_SOURCE_DIR})
set_tests_properties(model.e_ped50el.settling PROPERTIES LABELS "models;regression")
add_test(NAME model.validation.generator
  COMMAND ${MANIKIN_PYTHON3} ${PROJECT_SOURCE_DIR}/models/validation/make_validation.py --check)
set_tests_properties(model.validation.generator PROPERTIES LABELS "models")
# The Viano (1989) validation runs against the recorded verdicts (about 2 s in Release).
add_test(NAME model.validation.viano
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/models/validation_test.sh
          $<TARGET_FILE:manikin-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(model.validation.viano PROPERTIES LABELS "models;regression")
# The e_ped50el scenario DEFINEs: a changed deck starts as they say, the summary reports them,
# variants settle and run (about 10 s in Release; uses manikin-check and manikin-jntpos next to
# manikin-sim).
add_test(NAME model.e_ped50el.scenario
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/models/e_ped50el_scenario_test.sh
          $<TARGET_FILE:manikin-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(model.e_ped50el.scenario PROPERTIES LABELS "models;regression")

# Every executable: --help, an unknown option, a repeated single-value option (exit 2).
add_test(NAME tool.all_command_lines
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/all_tools_cli_test.sh
          $<TARGET_FILE:manikin-check> $<TARGET_FILE:manikin-sim> $<TARGET_FILE:manikin-injury>
          $<TARGET_FILE:manikin-jntpos> $<TARGET_FILE:manikin-scale> $<TARGET_FILE:manikin-render>
          $<TARGET_FILE:manikin-deckref>)
set_tests_properties(tool.all_command_lines PROPERTIES LABELS "tools")

# An outside client of the installed package, built without the libraries' -march=native,
# compiles two decks and steps them (tests/client/; about a minute: it installs, configures
# and compiles a program).
add_test(NAME build.client_without_native
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/client/client_test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/client
          ${CMAKE_CXX_COMPILER})
set_tests_properties(build.client_without_native PROPERTIES LABELS "build")
# The size rules of STYLE.md (files at most 900 lines, functions at most 120) over the libraries.
add_test(NAME build.check_sizes
  COMMAND ${MANIKIN_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/check-sizes.py ${PROJECT_SOURCE_DIR})
set_tests_properties(build.check_sizes PROPERTIES LABELS "build;style")
