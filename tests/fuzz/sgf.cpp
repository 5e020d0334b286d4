// SGF text: the tree parser, the Go record on top of it and its replay.
// Beyond "no crash": damage is an SgfError, never another failure, and a
// record read back from the text write_go makes of it is the same record.
#include <cstdint>
#include <string>
#include <string_view>

#include "gtp/sgf.h"
#include "tests/fuzz/check.h"

namespace {

using namespace arbor;

bool same_game(const sgf::GoRecord& a, const sgf::GoRecord& b) {
  // Offsets point into the text, which writing changes.
  return a.size == b.size && a.komi == b.komi && a.komi_given == b.komi_given &&
         a.rules == b.rules && a.black == b.black && a.white == b.white && a.result == b.result &&
         a.date == b.date && a.handicap == b.handicap && a.setup == b.setup &&
         a.to_move == b.to_move && a.moves == b.moves && a.comments == b.comments;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    sgf::parse(text);
  } catch (const sgf::SgfError&) {
  }
  sgf::GoRecord record;
  try {
    record = sgf::read_go(text);
  } catch (const sgf::SgfError&) {
    return 0;
  }
  const std::string written = sgf::write_go(record);
  sgf::GoRecord again;
  try {
    again = sgf::read_go(written);
  } catch (const sgf::SgfError& e) {
    arbor::fuzz::fail(std::string("write_go wrote text read_go refuses: ") + e.what() + "\n" +
                      written);
  }
  arbor::fuzz::require(same_game(record, again), "the record changed on a round trip:\n" + written);
  try {
    sgf::replay(record);
  } catch (const sgf::SgfError&) {
  }
  return 0;
}
