add_library(arbor_nn STATIC net_config.cpp winograd.cpp model.cpp loss.cpp optimizer.cpp training.cpp
  inference.cpp weight_file.cpp)
target_link_libraries(arbor_nn PUBLIC arbor_core PRIVATE Eigen3::Eigen)
# Eigen unoptimised is two orders of magnitude slower; the debug and
# sanitizer builds still check this code (bounds, UB), just optimised.
target_compile_options(arbor_nn PRIVATE $<$<CONFIG:Debug>:-O2>)
