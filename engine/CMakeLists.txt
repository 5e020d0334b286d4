add_library(arbor_engine STATIC time_control.cpp)
target_link_libraries(arbor_engine PUBLIC arbor_games Threads::Threads)
