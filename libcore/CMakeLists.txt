# manikin::core — the deck language, diagnostics, math and file formats. Eigen is public,
# tinyxml2 is private: no tinyxml2 type appears in a public header.
add_library(manikin_core
  src/assert.cc
  src/characteristic.cc
  src/check.cc
  src/check_structure.cc
  src/deck.cc
  src/deck_index.cc
  src/deck_reader.cc
  src/deck_reference_doc.cc
  src/deck_writer.cc
  src/diagnostics.cc
  src/expression.cc
  src/function.cc
  src/geometry.cc
  src/jntpos.cc
  src/joint_types.cc
  src/jntpos_import.cc
  src/control_file.cc
  src/kinematics_file.cc
  src/number.cc
  src/output_file.cc
  src/round_trip.cc
  src/schema.cc
  src/schema_table.cc
  src/table.cc
  src/text.cc
  src/time_history.cc
  src/xml_scan.cc
)
add_library(manikin::core ALIAS manikin_core)
target_include_directories(manikin_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(manikin_core PUBLIC Eigen3::Eigen PRIVATE tinyxml2::tinyxml2)
target_link_libraries(manikin_core PRIVATE HDF5::HDF5)  # only in src/kinematics_file.cc

# MANIKIN_ASSERT (manikin/core/assert.h) is active in Debug builds; this option (and the
# sanitizer build) turns it on in every build type, for every target that links manikin::core.
option(MANIKIN_ASSERTS "Check MANIKIN_ASSERT invariants in every build type" OFF)
if(MANIKIN_ASSERTS OR MANIKIN_SANITIZE)
  target_compile_definitions(manikin_core PUBLIC MANIKIN_ENABLE_ASSERTS)
endif()
# Eigen aligns fixed-size matrices to the widest SIMD unit the compiler targets (16 bytes with
# SSE2, 32 with AVX) and allocates its heap blocks with its own allocator when that is wider
# than malloc's 16. Pinned for the libraries and every client: 16-byte alignment, heap blocks
# from malloc, so that Model, State and Data have one layout and one allocator whether or not
# a file is built with -march=native (docs/architecture.md, "Building and compile flags").
target_compile_definitions(manikin_core PUBLIC EIGEN_MAX_ALIGN_BYTES=16
                                               EIGEN_MAX_STATIC_ALIGN_BYTES=16
                                               EIGEN_MALLOC_ALREADY_ALIGNED=1)
