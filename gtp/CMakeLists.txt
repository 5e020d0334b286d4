add_library(arbor_gtp STATIC sgf.cpp gtp_engine.cpp gtp_client.cpp)
target_link_libraries(arbor_gtp PUBLIC arbor_games)
