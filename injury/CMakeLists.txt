# manikin::injury — SAE J211/1 channel filters, the injury criteria and the PEAK and INJURY
# files, on signals from a run or from any CSV (manikin-injury). Depends on libcore only:
# manikin-injury links no solver code.
add_library(manikin_injury
  src/criteria.cc
  src/filter.cc
  src/injury.cc
)
# The injury data tables (injury/data/*.csv) are embedded at build time; a change to a CSV
# re-runs the configuration.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/nij_intercepts.csv MANIKIN_NIJ_CSV)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/nkm_intercepts.csv MANIKIN_NKM_CSV)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/limit_curves.csv MANIKIN_LIMIT_CSV)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/cti_intercepts.csv MANIKIN_CTI_CSV)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/nij_intercepts.csv
             ${CMAKE_CURRENT_SOURCE_DIR}/data/nkm_intercepts.csv ${CMAKE_CURRENT_SOURCE_DIR}/data/limit_curves.csv
             ${CMAKE_CURRENT_SOURCE_DIR}/data/cti_intercepts.csv)
configure_file(src/injury_data.cc.in ${CMAKE_CURRENT_BINARY_DIR}/injury_data.cc @ONLY)
target_sources(manikin_injury PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/injury_data.cc)
add_library(manikin::injury ALIAS manikin_injury)
target_include_directories(manikin_injury
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(manikin_injury PUBLIC manikin::core)
