#include "gtp/sgf.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/go_position.h"
#include "tests/support/process.h"

namespace arbor {
namespace {

using go::kBlack;
using go::kWhite;

go::State random_game(int size, std::uint64_t seed, int plies, int handicap = 0) {
  Rng rng(seed);
  go::State s(size);
  if (handicap > 0) {
    const auto stones = go::fixed_handicap(s.board(), handicap);
    for (go::Point p : *stones) EXPECT_TRUE(s.set_setup_stone(p, kBlack));
    s.set_to_move(kWhite);
  }
  ActionList actions;
  for (int i = 0; i < plies && !s.is_terminal(); ++i) {
    s.legal_actions(actions);
    s.apply(actions[rng.uniform(static_cast<std::uint32_t>(actions.size()))]);
  }
  return s;
}

int error_offset(const std::string& text) {
  try {
    sgf::replay(sgf::read_go(text));
  } catch (const sgf::SgfError& e) {
    return static_cast<int>(e.offset());
  }
  return -1;
}

std::string error_reason(const std::string& text) {
  try {
    sgf::replay(sgf::read_go(text));
  } catch (const sgf::SgfError& e) {
    return e.reason();
  }
  return "";
}

TEST(Sgf, WrittenGamesReadBackToTheSameGame) {
  int games = 0;
  for (int size : {5, 9, 13, 19})
    for (int g = 0; g < 10; ++g) {
      const int handicap = size >= 9 && g % 3 == 0 ? 2 + g % 7 : 0;
      const go::State s =
          random_game(size, static_cast<std::uint64_t>(size * 100 + g), 400, handicap);
      auto record = sgf::record_of(s, "Arbor [test]", "Random\\player", "B+R");
      record.comments[0] = "root comment with ] and \\ inside";
      if (record.comments.size() > 3) record.comments[3] = "third move";
      const std::string text = sgf::write_go(record);
      const sgf::GoRecord back = sgf::read_go(text);
      EXPECT_EQ(back.size, size);
      EXPECT_EQ(back.black, "Arbor [test]");
      EXPECT_EQ(back.white, "Random\\player");
      EXPECT_EQ(back.comments, record.comments);
      EXPECT_EQ(back.handicap, handicap);
      ASSERT_EQ(back.moves.size(), s.moves().size());
      const go::State replayed = sgf::replay(back);
      EXPECT_EQ(replayed.board().stones_hash(), s.board().stones_hash());
      EXPECT_EQ(replayed.color_to_move(), s.color_to_move());
      EXPECT_EQ(replayed.rules().komi, s.rules().komi);
      EXPECT_EQ(sgf::write_go(back), text);  // a fixed point
      ++games;
    }
  EXPECT_EQ(games, 40);
}

TEST(Sgf, SetupIsThePlacementItLeaves) {
  // A point set twice counts by its last value; one left empty is no
  // setup; Black's stones come first. Writing used to group the setup by
  // colour and so reorder an AE before the AB it undid (found by the sgf
  // fuzz target).
  const sgf::GoRecord r = sgf::read_go("(;SZ[5]AW[cc]AB[aa][bb]AE[aa];AB[aa][dd]AE[bb])");
  const auto point = [](int row, int col) { return go::Board(5).point(row, col); };
  const std::vector<go::Move> expected = {
      {point(0, 0), kBlack}, {point(3, 3), kBlack}, {point(2, 2), kWhite}};
  EXPECT_EQ(r.setup, expected);
  const sgf::GoRecord back = sgf::read_go(sgf::write_go(r));
  EXPECT_EQ(back.setup, expected);
  const go::State s = sgf::replay(back);
  EXPECT_EQ(s.board().at(point(0, 0)), kBlack);
  EXPECT_EQ(s.board().at(point(0, 1)), go::kEmpty);
}

TEST(Sgf, ReadsWhatOtherProgramsWrite) {
  // FF[3]-style lower-case letters in identifiers, a soft line break and
  // escapes in a comment, passes as [] and [tt], a rectangle of setup
  // stones, a side variation, and the main line followed.
  const std::string text =
      "(;FF[3]GaMe[1]SZ[9]KoMi[6.5]PB[Black\\]s name]C[line one\\\nstill one]"
      "AB[aa:bb]AW[ee]PL[W]"
      ";W[cc];B[]"
      "(;W[tt];B[dd]C[main])"
      "(;W[gg]))";
  const auto r = sgf::read_go(text);
  EXPECT_EQ(r.size, 9);
  EXPECT_EQ(r.komi, 6.5f);
  EXPECT_EQ(r.black, "Black]s name");
  EXPECT_EQ(r.comments[0], "line onestill one");
  EXPECT_EQ(r.setup.size(), 5u);  // aa ba ab bb, and ee
  EXPECT_EQ(r.to_move, kWhite);
  ASSERT_EQ(r.moves.size(), 4u);
  EXPECT_EQ(r.moves[1].point, go::kNoPoint);
  EXPECT_EQ(r.moves[2].point, go::kNoPoint);  // tt is a pass on 19x19 and below
  EXPECT_EQ(r.comments.back(), "main");
  const go::State s = sgf::replay(r);
  EXPECT_EQ(testing::stone_at(s, "D6"), kBlack);  // dd: column d, row 4 from the top
  EXPECT_EQ(testing::stone_at(s, "A9"), kBlack);
  EXPECT_EQ(testing::stone_at(s, "E5"), kWhite);
  EXPECT_EQ(sgf::parse(text).front().children.size(), 1u);
}

TEST(Sgf, ErrorsNameTheByteAndTheReason) {
  EXPECT_EQ(error_offset(""), 0);
  EXPECT_EQ(error_offset("garbage"), 0);
  EXPECT_EQ(error_reason("garbage"), "expected '(' to start a game tree, found 'g'");
  EXPECT_EQ(error_offset("(;SZ[9];B[aa]"), 0);   // never closed
  EXPECT_EQ(error_offset("(;SZ[9];B[aa"), 9);    // value never closed
  EXPECT_EQ(error_offset("(;SZ[9];B[zz])"), 9);  // off the board
  EXPECT_EQ(error_reason("(;SZ[9];B[zz])"), "point 'zz' is off the board");
  EXPECT_EQ(error_offset("(;SZ[9];B[a])"), 9);  // not a point
  EXPECT_EQ(error_offset("(;SZ[25])"), 4);      // unsupported size
  EXPECT_EQ(error_reason("(;SZ[9:13])"), "rectangular boards (SZ[9:13]) are not supported");
  EXPECT_EQ(error_offset("(;SZ[9];B[aa];W[aa])"), 15);  // occupied
  EXPECT_EQ(error_reason("(;SZ[9];B[aa];W[aa])"), "illegal move W A9 (occupied)");
  EXPECT_EQ(error_offset("(;SZ[9]B)"), 8);  // property without value
  EXPECT_EQ(error_offset("(;SZ[9]))"), 8);  // a stray ')'
  EXPECT_EQ(error_offset("()"), 1);         // empty tree
  EXPECT_EQ(error_offset("(;GM[3])"), 4);   // not Go
  EXPECT_EQ(error_offset("(;KM[seven])"), 4);
  EXPECT_EQ(error_offset("(;SZ[9];B[aa]W[bb])"), 7);  // both colours in one node
  EXPECT_EQ(error_offset(std::string("(;C[\x01\xff]\x02)")), 7);
  EXPECT_EQ(error_offset("(;SZ[5]AB[ab][ba]AW[aa])"), 19);  // setup stone without liberties
  // Deep nesting is an error, not a stack overflow.
  std::string deep = "(;";
  for (int i = 0; i < 200000; ++i) deep += "(;";
  EXPECT_EQ(error_reason(deep), "variations nested too deeply");
}

TEST(Sgf, MutatedInputsNeverCrashOrHang) {
  // Thousands of damaged copies of a real record: bytes flipped, cut,
  // doubled, deleted. Each must parse or fail with an SgfError.
#ifdef NDEBUG
  constexpr int kMutations = 20000;
#else
  constexpr int kMutations = 5000;
#endif
  const std::string base = sgf::write_go(sgf::record_of(random_game(9, 5, 120, 3)));
  Rng rng(2024);
  int parsed = 0, rejected = 0;
  const std::string alphabet = "()[];\\:abtzAWBE019 \n\x00\xff";
  for (int i = 0; i < kMutations; ++i) {
    std::string t = base;
    const int edits = 1 + static_cast<int>(rng.uniform(4));
    for (int e = 0; e < edits && !t.empty(); ++e) {
      const std::size_t at = rng.uniform(static_cast<std::uint32_t>(t.size()));
      switch (rng.uniform(5)) {
        case 0:
          t[at] = alphabet[rng.uniform(static_cast<std::uint32_t>(alphabet.size()))];
          break;
        case 1:
          t.erase(at, 1 + rng.uniform(8));
          break;
        case 2:
          t.insert(at, 1, alphabet[rng.uniform(static_cast<std::uint32_t>(alphabet.size()))]);
          break;
        case 3:
          t.resize(at);
          break;
        default:
          t.insert(at, t.substr(at, 1 + rng.uniform(30)));
          break;
      }
    }
    try {
      const auto r = sgf::read_go(t);
      sgf::replay(r);
      ++parsed;
    } catch (const sgf::SgfError& err) {
      ASSERT_LE(err.offset(), t.size()) << err.what();
      ++rejected;
    }
  }
  EXPECT_GT(parsed, 0);
  EXPECT_GT(rejected, kMutations / 4);
}

TEST(Sgf, GnuGoLoadsWhatArborWrites) {
  // GNU Go's loadsgf is an independent SGF reader: the stones it reports
  // must be the ones Arbor's board holds.
  const go::State s = random_game(9, 77, 60, 2);
  testing::TempDir dir;
  const std::string path = dir.file("game.sgf");
  std::ofstream(path) << sgf::write_go(sgf::record_of(s));
  const auto r =
      testing::run_process({"/usr/games/gnugo", "--mode", "gtp"},
                           "loadsgf " + path + "\nlist_stones black\nlist_stones white\nquit\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> replies;
  std::size_t start = 0;
  while (true) {
    const auto end = r.out.find("\n\n", start);
    if (end == std::string::npos) break;
    replies.push_back(r.out.substr(start, end - start));
    start = end + 2;
  }
  ASSERT_GE(replies.size(), 3u) << r.out;
  EXPECT_EQ(replies[0], std::string("= ") + (s.color_to_move() == kBlack ? "black" : "white"));
  for (int k = 0; k < 2; ++k) {
    const go::Color color = k == 0 ? kBlack : kWhite;
    std::set<std::string> expected, got;
    for (int i = 0; i < 81; ++i)
      if (s.board().at(s.point_of(i)) == color) expected.insert(s.action_to_string(i));
    std::istringstream in(replies[static_cast<std::size_t>(k + 1)].substr(1));
    for (std::string v; in >> v;) got.insert(v);
    EXPECT_EQ(got, expected) << (k == 0 ? "black" : "white");
  }
}

}  // namespace
}  // namespace arbor
