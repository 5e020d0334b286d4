configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/arbor_version.h @ONLY)

add_library(arbor_cli_options STATIC options.cpp)
target_link_libraries(arbor_cli_options PUBLIC arbor_core CLI11::CLI11 tomlplusplus::tomlplusplus)

add_executable(arbor main.cpp play.cpp bench.cpp)
target_include_directories(arbor PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(arbor PRIVATE arbor_cli_options arbor_engine arbor_games)
