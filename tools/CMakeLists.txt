# One thin executable per tool (STYLE.md §5); shared command-line code in common/.
add_library(manikin_cli STATIC common/cli.cc)
target_include_directories(manikin_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(manikin_cli PUBLIC manikin::core)

add_executable(manikin-check check/main.cc)
target_link_libraries(manikin-check PRIVATE manikin_cli manikin::sim)

# Maintainer tool: writes docs/deck-reference.md from the schema table (`make docs`).
add_executable(manikin-deckref deckref/main.cc)
target_link_libraries(manikin-deckref PRIVATE manikin_cli)

add_executable(manikin-sim sim/main.cc)
target_link_libraries(manikin-sim PRIVATE manikin_cli manikin::sim)

add_executable(manikin-injury injury/main.cc)
target_link_libraries(manikin-injury PRIVATE manikin_cli manikin::injury)

add_executable(manikin-render render/main.cc)
target_link_libraries(manikin-render PRIVATE manikin_cli manikin::render)

add_executable(manikin-jntpos jntpos/main.cc)
target_link_libraries(manikin-jntpos PRIVATE manikin_cli)

add_executable(manikin-scale scale/main.cc)
target_link_libraries(manikin-scale PRIVATE manikin_cli manikin::scale)
