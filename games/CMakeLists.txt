add_library(arbor_games STATIC
  tictactoe.cpp mnk.cpp nim.cpp symmetry.cpp
  go/board.cpp go/ladder.cpp go/state.cpp go/ownership.cpp go/move_features.cpp
  gomoku/patterns.cpp gomoku/state.cpp gomoku/vcf.cpp gomoku/openings.cpp stratego/state.cpp stratego/belief.cpp)
target_link_libraries(arbor_games PUBLIC arbor_core)
