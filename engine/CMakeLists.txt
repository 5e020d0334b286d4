# Header-only: the search is templated on the game.
add_library(arbor_engine INTERFACE)
target_link_libraries(arbor_engine INTERFACE arbor_games Threads::Threads)
