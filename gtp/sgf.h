// SGF (FF[4]) for Go: a general parser for the tree, and the Go record on
// top of it. Damaged input of any kind (unbalanced brackets, bad points,
// illegal moves, unknown sizes, truncation, binary garbage) is an SgfError
// carrying the byte offset and the reason; nothing crashes or loops.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "games/go/state.h"

namespace arbor::sgf {

class SgfError : public std::runtime_error {
 public:
  SgfError(std::size_t offset, const std::string& reason)
      : std::runtime_error("SGF error at byte " + std::to_string(offset) + ": " + reason),
        offset_(offset),
        reason_(reason) {}
  std::size_t offset() const { return offset_; }
  const std::string& reason() const { return reason_; }

 private:
  std::size_t offset_;
  std::string reason_;
};

struct Property {
  std::string id;
  std::vector<std::string> values;         // unescaped
  std::vector<std::size_t> value_offsets;  // where each value's '[' stands
};

struct Node {
  std::vector<Property> properties;
  std::vector<Node> children;  // the first child is the main line
  std::size_t offset = 0;      // where the node's ';' stands
  const Property* find(std::string_view id) const;
};

// The game trees of a collection, each as its root node.
std::vector<Node> parse(std::string_view text);

// A Go game record: the root's game information, setup, and the main line.
struct GoRecord {
  int size = 19;
  float komi = 0.0f;
  bool komi_given = false;
  std::string rules, black, white, result, date;
  int handicap = 0;
  std::vector<go::Move> setup;     // AB/AW, and AE as kEmpty
  go::Color to_move = go::kEmpty;  // PL, if given
  std::vector<go::Move> moves;     // the main line
  std::vector<std::size_t> move_offsets;
  std::vector<std::string> comments;  // one per move (may be empty); root comment first
};

// Reads the first game of a collection (GM[1] or no GM), following the main
// line. Throws SgfError.
GoRecord read_go(std::string_view text);

// Replays a record into a State, checking every setup stone and move.
// Throws SgfError (with the offending move's offset) on an illegal move.
go::State replay(const GoRecord& record);

// FF[4] text of a record; read_go(write_go(r)) gives r back.
std::string write_go(const GoRecord& record);

// The record of a game played from an empty (or handicap-setup) board.
GoRecord record_of(const go::State& state, const std::string& black = "",
                   const std::string& white = "", const std::string& result = "");

std::string escape(std::string_view text);

}  // namespace arbor::sgf
