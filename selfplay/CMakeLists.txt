add_library(arbor_selfplay STATIC store.cpp store_copy.cpp sqlite.cpp sqlite_store.cpp postgres.cpp postgres_store.cpp)
target_link_libraries(arbor_selfplay PUBLIC arbor_core SQLite::SQLite3 PkgConfig::LIBPQ)
target_link_libraries(arbor_selfplay PUBLIC arbor_engine arbor_nn)
