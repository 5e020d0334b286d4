// A Gomocup session: the input's lines into one brain, as a manager would
// send them. Beyond "no crash": every answer is a line of its own (no line
// break inside), and after END nothing more is read.
#include <cstdint>
#include <string>
#include <string_view>

#include "gtp/gomocup.h"
#include "tests/fuzz/check.h"

namespace {

using namespace arbor;

// The first empty cell: fast and deterministic.
Action first_empty(const gomoku::State& s, const gomocup::MoveBudget&) {
  ActionList legal;
  s.legal_actions(legal);
  return legal.empty() ? Action{0} : legal[0];
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gomocup::Brain brain(first_empty, gomocup::About{});
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::size_t start = 0;
  for (int lines = 0; start < input.size() && lines < 400 && !brain.ended(); ++lines) {
    std::size_t end = input.find('\n', start);
    if (end == std::string_view::npos) end = input.size();
    const std::string_view line = input.substr(start, end - start);
    start = end + 1;
    for (const std::string& out : brain.handle(line))
      arbor::fuzz::require(out.find_first_of("\r\n") == std::string::npos,
                           "an answer holds a line break: " + out);
  }
  return 0;
}
