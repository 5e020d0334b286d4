add_library(arbor_games STATIC tictactoe.cpp nim.cpp symmetry.cpp)
target_link_libraries(arbor_games PUBLIC arbor_core)
