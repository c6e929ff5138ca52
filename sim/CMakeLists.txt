# manikin::sim — the solver: Model/State, kinematics, articulated-body dynamics,
# integrators, deck compilation, restraints, sensors and switches, the step (and, as issue 3
# continues, contacts and the run's output).
add_library(manikin_sim
  src/compile.cc
  src/compile_contacts.cc
  src/compile_fe.cc
  src/compile_loads.cc
  src/compile_outputs.cc
  src/compile_sensors.cc
  src/compile_tree.cc
  src/contacts.cc
  src/contacts_fe.cc
  src/dynamics.cc
  src/integrate.cc
  src/joint_coordinates.cc
  src/model.cc
  src/restraints.cc
  src/run.cc
  src/run_checks.cc
  src/stability.cc
  src/step.cc
  src/summary.cc
)
add_library(manikin::sim ALIAS manikin_sim)
target_include_directories(manikin_sim
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(manikin_sim PUBLIC manikin::core manikin::injury)
