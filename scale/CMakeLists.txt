# manikin::scale — anthropometric scaling of a parameterised model (manikin-scale): targets
# from measurements, tables or the public regressions, the scaled deck and its report.
# Depends on manikin::sim (it compiles the reference deck to measure it) and libcore.
add_library(manikin_scale
  src/scale.cc
  src/scaler.cc
  src/scale_report.cc
  src/scale_target.cc
)
# The public adult regression of the scaler (models/scaling/, derived by its script).
file(READ ${PROJECT_SOURCE_DIR}/models/scaling/regression_adult.csv MANIKIN_REGRESSION_ADULT_CSV)
file(READ ${PROJECT_SOURCE_DIR}/models/scaling/regression_child.csv MANIKIN_REGRESSION_CHILD_CSV)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/scaling/regression_adult.csv
             ${PROJECT_SOURCE_DIR}/models/scaling/regression_child.csv)
configure_file(src/scale_data.cc.in ${CMAKE_CURRENT_BINARY_DIR}/scale_data.cc @ONLY)
target_sources(manikin_scale PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/scale_data.cc)
add_library(manikin::scale ALIAS manikin_scale)
target_include_directories(manikin_scale
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(manikin_scale PUBLIC manikin::core PRIVATE manikin::sim)
