add_library(arbor_selfplay STATIC sqlite.cpp sqlite_store.cpp)
target_link_libraries(arbor_selfplay PUBLIC arbor_core SQLite::SQLite3)
target_link_libraries(arbor_selfplay PUBLIC arbor_engine arbor_nn)
