# manikin::sim — the solver: Model/State, kinematics, articulated-body dynamics,
# integrators, deck compilation, restraints, sensors and switches, the step (and, as issue 3
# continues, contacts and the run's output).
add_library(manikin_sim
  src/compile.cc
  src/compile_contacts.cc
  src/compile_loads.cc
  src/compile_outputs.cc
  src/compile_sensors.cc
  src/compile_tree.cc
  src/contacts.cc
  src/criteria.cc
  src/dynamics.cc
  src/filter.cc
  src/injury.cc
  src/integrate.cc
  src/joint_coordinates.cc
  src/model.cc
  src/restraints.cc
  src/run.cc
  src/run_checks.cc
  src/scale.cc
  src/scale_report.cc
  src/scale_target.cc
  src/stability.cc
  src/step.cc
  src/summary.cc
)
# The injury data tables (sim/data/*.csv) are embedded at build time; a change to a CSV
# re-runs the configuration.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/nij_intercepts.csv MANIKIN_NIJ_CSV)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/nkm_intercepts.csv MANIKIN_NKM_CSV)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/limit_curves.csv MANIKIN_LIMIT_CSV)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/cti_intercepts.csv MANIKIN_CTI_CSV)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/nij_intercepts.csv
             ${CMAKE_CURRENT_SOURCE_DIR}/data/nkm_intercepts.csv ${CMAKE_CURRENT_SOURCE_DIR}/data/limit_curves.csv
             ${CMAKE_CURRENT_SOURCE_DIR}/data/cti_intercepts.csv)
configure_file(src/injury_data.cc.in ${CMAKE_CURRENT_BINARY_DIR}/injury_data.cc @ONLY)
target_sources(manikin_sim PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/injury_data.cc)
# The public adult regression of the scaler (models/scaling/, derived by its script).
file(READ ${PROJECT_SOURCE_DIR}/models/scaling/regression_adult.csv MANIKIN_REGRESSION_ADULT_CSV)
file(READ ${PROJECT_SOURCE_DIR}/models/scaling/regression_child.csv MANIKIN_REGRESSION_CHILD_CSV)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/scaling/regression_adult.csv
             ${PROJECT_SOURCE_DIR}/models/scaling/regression_child.csv)
configure_file(src/scale_data.cc.in ${CMAKE_CURRENT_BINARY_DIR}/scale_data.cc @ONLY)
target_sources(manikin_sim PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/scale_data.cc)
add_library(manikin::sim ALIAS manikin_sim)
target_include_directories(manikin_sim
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(manikin_sim PUBLIC manikin::core)
