// The GTP engine against the protocol: replies, errors, state, analysis, and
// a fuzz of random and mutated command streams.
#include "gtp/gtp_engine.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "tests/support/process.h"

namespace arbor {
namespace {

// Plays the first legal point in reading order (or passes), and reports a
// fixed analysis: deterministic, so transcripts can be compared.
class ScriptedPlayer final : public gtp::GoPlayer {
 public:
  go::Point genmove(
      const go::State& s, go::Color color, const gtp::ThinkLimits&, bool* resign,
      const std::function<bool(const std::vector<gtp::MoveInfo>&)>* analysis) override {
    *resign = false;
    go::Point move = go::kNoPoint;
    for (int i = 0; i < s.size() * s.size() && move == go::kNoPoint; ++i)
      if (s.is_legal_move(color, s.point_of(i))) move = s.point_of(i);
    if (analysis != nullptr) {
      gtp::MoveInfo a{move, 40, 0.55f, 0.25f, 0.5f, {move}};
      gtp::MoveInfo b{go::kNoPoint, 10, 0.45f, 0.05f, 0.3f, {go::kNoPoint}};
      while ((*analysis)({a, b})) {
      }
    }
    return move;
  }
};

gtp::GtpEngine make_engine() {
  gtp::GtpConfig config;
  config.version = "0.1.0";
  config.ownership_playouts = 50;
  return gtp::GtpEngine(std::make_unique<ScriptedPlayer>(), config);
}

std::string session(const std::string& input) {
  auto engine = make_engine();
  std::istringstream in(input);
  std::ostringstream out;
  engine.run(in, out);
  return out.str();
}

TEST(Gtp, RepliesCarryIdsAndEndWithABlankLine) {
  auto e = make_engine();
  EXPECT_EQ(e.handle_line("protocol_version"), "= 2\n\n");
  EXPECT_EQ(e.handle_line("17 name"), "=17 Arbor\n\n");
  EXPECT_EQ(e.handle_line("  3\tversion  \r"), "=3 0.1.0\n\n");
  EXPECT_EQ(e.handle_line("# just a comment"), "");
  EXPECT_EQ(e.handle_line("   "), "");
  EXPECT_EQ(e.handle_line("name # trailing comment"), "= Arbor\n\n");
  EXPECT_EQ(e.handle_line("4 frobnicate"), "?4 unknown command\n\n");
  EXPECT_EQ(e.handle_line("NAME"), "? unknown command\n\n");  // command names are case-sensitive
  EXPECT_EQ(e.handle_line("9"), "?9 missing command\n\n");
  EXPECT_EQ(e.handle_line("known_command genmove"), "= true\n\n");
  EXPECT_EQ(e.handle_line("known_command frobnicate"), "= false\n\n");
  // Written out here, not taken from the engine's own table: a command
  // dropped from the table or answered without being listed fails.
  const std::vector<std::string> expected = {"protocol_version",
                                             "name",
                                             "version",
                                             "known_command",
                                             "list_commands",
                                             "quit",
                                             "boardsize",
                                             "clear_board",
                                             "komi",
                                             "play",
                                             "genmove",
                                             "reg_genmove",
                                             "kgs-genmove_cleanup",
                                             "undo",
                                             "showboard",
                                             "final_score",
                                             "final_status_list",
                                             "time_settings",
                                             "kgs-time_settings",
                                             "time_left",
                                             "fixed_handicap",
                                             "place_free_handicap",
                                             "set_free_handicap",
                                             "loadsgf",
                                             "printsgf",
                                             "cputime",
                                             "gogui-analyze_commands",
                                             "arbor-ownership",
                                             "arbor-visits",
                                             "lz-analyze",
                                             "lz-genmove_analyze",
                                             "kata-analyze",
                                             "kata-genmove_analyze"};
  std::string listed = "= ";
  for (std::size_t i = 0; i < expected.size(); ++i)
    listed += expected[i] + (i + 1 < expected.size() ? "\n" : "\n\n");
  EXPECT_EQ(e.handle_line("list_commands"), listed);
  for (const auto& c : expected) EXPECT_EQ(e.handle_line("known_command " + c), "= true\n\n") << c;
}

TEST(Gtp, BoardCommandsKeepTheGame) {
  auto e = make_engine();
  EXPECT_EQ(e.handle_line("boardsize 4"), "? unacceptable size\n\n");
  EXPECT_EQ(e.handle_line("boardsize 20"), "? unacceptable size\n\n");
  EXPECT_EQ(e.handle_line("boardsize nine"), "? boardsize not an integer\n\n");
  EXPECT_EQ(e.handle_line("boardsize 13"), "=\n\n");
  EXPECT_EQ(e.state().size(), 13);
  EXPECT_EQ(e.handle_line("komi 6.5"), "=\n\n");
  EXPECT_EQ(e.handle_line("komi lots"), "? komi not a float\n\n");
  EXPECT_EQ(e.state().rules().komi, 6.5f);
  EXPECT_EQ(e.handle_line("play B D4"), "=\n\n");
  EXPECT_EQ(e.handle_line("play white d4"), "? illegal move\n\n");
  EXPECT_EQ(e.handle_line("play red d5"), "? invalid color\n\n");
  EXPECT_EQ(e.handle_line("play w Z99"), "? invalid vertex\n\n");
  EXPECT_EQ(e.handle_line("play w"), "? syntax error: play COLOR VERTEX\n\n");
  EXPECT_EQ(e.handle_line("play b e5"), "=\n\n");  // the same colour twice is allowed in GTP
  EXPECT_EQ(e.handle_line("genmove w"), "= A13\n\n");
  EXPECT_EQ(e.state().moves().size(), 3u);
  EXPECT_EQ(e.handle_line("undo"), "=\n\n");
  EXPECT_EQ(e.handle_line("undo"), "=\n\n");
  EXPECT_EQ(e.state().moves().size(), 1u);
  EXPECT_EQ(e.handle_line("undo"), "=\n\n");
  EXPECT_EQ(e.handle_line("undo"), "? cannot undo\n\n");
  EXPECT_EQ(e.handle_line("clear_board"), "=\n\n");
  EXPECT_EQ(e.state().rules().komi, 6.5f);  // komi survives clear_board
  EXPECT_TRUE(e.state().moves().empty());
  const std::string board = e.handle_line("showboard");
  EXPECT_EQ(board.rfind("= \n", 0), 0u);
  EXPECT_NE(board.find(" 13 . . ."), std::string::npos);
}

TEST(Gtp, HandicapCommands) {
  auto e = make_engine();
  EXPECT_EQ(e.handle_line("boardsize 19"), "=\n\n");
  EXPECT_EQ(e.handle_line("fixed_handicap 4"), "= D16 Q16 D4 Q4\n\n");
  EXPECT_EQ(e.state().color_to_move(), go::kWhite);
  EXPECT_EQ(e.handle_line("fixed_handicap 2"), "? board not empty\n\n");
  EXPECT_EQ(e.handle_line("clear_board"), "=\n\n");
  EXPECT_EQ(e.handle_line("fixed_handicap 10"), "? invalid handicap\n\n");
  EXPECT_EQ(e.handle_line("set_free_handicap C3 C3"), "? bad vertex list\n\n");
  EXPECT_EQ(e.handle_line("set_free_handicap C3 R17 K10"), "=\n\n");
  EXPECT_EQ(e.state().setup().size(), 3u);
  EXPECT_EQ(e.handle_line("clear_board"), "=\n\n");
  const std::string free = e.handle_line("place_free_handicap 12");
  EXPECT_EQ(std::count(free.begin(), free.end(), ' '), 12) << free;
  EXPECT_EQ(e.state().setup().size(), 12u);
}

TEST(Gtp, ScoresAFinishedGameByArea) {
  auto e = make_engine();
  EXPECT_EQ(e.handle_line("boardsize 5"), "=\n\n");
  EXPECT_EQ(e.handle_line("komi 0.5"), "=\n\n");
  EXPECT_EQ(e.handle_line("play b c3"), "=\n\n");
  EXPECT_EQ(e.handle_line("play w pass"), "=\n\n");
  EXPECT_EQ(e.handle_line("play b pass"), "=\n\n");
  EXPECT_EQ(e.handle_line("final_score"), "= B+24.5\n\n");
  EXPECT_EQ(e.handle_line("final_status_list dead"), "=\n\n");
  EXPECT_EQ(e.handle_line("final_status_list alive"), "= C3\n\n");
  EXPECT_EQ(e.handle_line("final_status_list zombie"), "? invalid status\n\n");
}

TEST(Gtp, DeadStonesAreFoundByOwnership) {
  // A white stone in a two-point space inside Black's wall (D4, with E4
  // its last liberty) is dead: Black takes it at E4 in nearly every playout.
  auto e = make_engine();
  EXPECT_EQ(e.handle_line("boardsize 7"), "=\n\n");
  for (const char* m : {"b c4", "b d5", "b e5", "b f4", "b d3", "b e3", "w b6", "w a7", "w d4"})
    ASSERT_EQ(e.handle_line(std::string("play ") + m), "=\n\n") << m;
  const std::string dead = e.handle_line("final_status_list dead");
  EXPECT_NE(dead.find("D4"), std::string::npos) << dead;
  EXPECT_EQ(dead.find("C4"), std::string::npos) << dead;
  const std::string alive = e.handle_line("final_status_list alive");
  EXPECT_NE(alive.find("C4"), std::string::npos) << alive;
}

TEST(Gtp, ASekiIsCountedAliveWithItsSharedLibertyForNobody) {
  // 5 . X X X O    Black's chain (ten stones) has its eye A5 and D3; White's
  // 4 X X O O O    (twelve) has its eye D1 and D3. Whoever fills D3 is taken:
  // 3 X X X . O    a seki. Random playouts would let the side to move fill
  // 2 X X O O O    it and lose the chain. Counted by hand: Black 10 + A5,
  // 1 O O O . O    White 12 + D1, D3 nobody's: W+2, and komi 7: W+9.
  auto e = make_engine();
  EXPECT_EQ(e.handle_line("boardsize 5"), "=\n\n");
  for (const char* m :
       {"b b5", "b c5", "b d5", "b a4", "b b4", "b a3", "b b3", "b c3", "b a2", "b b2", "w e5",
        "w c4", "w d4", "w e4", "w e3", "w c2", "w d2", "w e2", "w a1", "w b1", "w c1", "w e1"})
    ASSERT_EQ(e.handle_line(std::string("play ") + m), "=\n\n") << m;
  EXPECT_EQ(e.handle_line("final_score"), "= W+9\n\n");
  EXPECT_EQ(e.handle_line("final_status_list dead"), "=\n\n");
  const std::string seki = e.handle_line("final_status_list seki");
  for (const char* stone : {"B5", "A2", "C3", "E5", "A1", "E1"})
    EXPECT_NE(seki.find(stone), std::string::npos) << stone << " in " << seki;
}

TEST(Gtp, VisitsAnalyzeCommandLabelsTheCandidates) {
  auto e = make_engine();
  EXPECT_NE(e.handle_line("gogui-analyze_commands").find("gfx/Visits/arbor-visits"),
            std::string::npos);
  // The scripted player reports A9 with 40 visits and a pass (not drawn).
  EXPECT_EQ(e.handle_line("arbor-visits"), "= LABEL A9 40\n\n");
}

TEST(Gtp, TimeCommands) {
  auto e = make_engine();
  EXPECT_EQ(e.handle_line("time_settings 300 30 5"), "=\n\n");
  EXPECT_EQ(e.handle_line("time_settings 300 30"), "? syntax error\n\n");
  EXPECT_EQ(e.handle_line("time_settings -1 30 5"), "? syntax error\n\n");
  EXPECT_EQ(e.handle_line("time_left b 120 0"), "=\n\n");
  EXPECT_EQ(e.handle_line("time_left w 25 4"), "=\n\n");
  EXPECT_EQ(e.handle_line("time_left w x 4"), "? syntax error\n\n");
  EXPECT_EQ(e.handle_line("kgs-time_settings byoyomi 600 30 5"), "=\n\n");
  EXPECT_EQ(e.handle_line("kgs-time_settings canadian 600 300 25"), "=\n\n");
  EXPECT_EQ(e.handle_line("kgs-time_settings absolute 60"), "=\n\n");
  EXPECT_EQ(e.handle_line("kgs-time_settings none"), "=\n\n");
  EXPECT_EQ(e.handle_line("kgs-time_settings hourglass 60"), "? syntax error\n\n");
  EXPECT_EQ(e.handle_line("cputime").substr(0, 2), "= ");
}

TEST(Gtp, LoadsAndPrintsSgf) {
  testing::TempDir dir;
  const std::string path = dir.file("game.sgf");
  std::ofstream(path) << "(;GM[1]SZ[9]KM[5.5];B[ee];W[cc];B[gc];W[cg])";
  auto e = make_engine();
  EXPECT_EQ(e.handle_line("loadsgf " + path), "= black\n\n");
  EXPECT_EQ(e.state().moves().size(), 4u);
  EXPECT_EQ(e.state().rules().komi, 5.5f);
  EXPECT_EQ(e.handle_line("loadsgf " + path + " 3"), "= black\n\n");  // before move 3
  EXPECT_EQ(e.state().moves().size(), 2u);
  EXPECT_EQ(e.handle_line("loadsgf " + dir.file("missing.sgf")), "? cannot load file\n\n");
  std::ofstream(dir.file("bad.sgf")) << "(;SZ[9];B[ee];W[ee])";
  const std::string bad = e.handle_line("loadsgf " + dir.file("bad.sgf"));
  EXPECT_EQ(bad.rfind("? cannot load file: SGF error at byte 15: illegal move W E5 (occupied)", 0),
            0u)
      << bad;
  EXPECT_EQ(e.state().moves().size(), 2u) << "a failed load leaves the game alone";
  const std::string sgf = e.handle_line("printsgf");
  EXPECT_NE(sgf.find(";B[ee]\n;W[cc])"), std::string::npos) << sgf;
  EXPECT_EQ(e.handle_line("printsgf " + dir.file("out.sgf")), "=\n\n");
  EXPECT_EQ(e.handle_line("loadsgf " + dir.file("out.sgf")), "= black\n\n");
}

TEST(Gtp, SabakiSessionMatchesTheGoldenTranscript) {
  // What Sabaki sends on connect and while analysing, then the new line that
  // stops the analysis.
  const std::string input =
      "1 name\n2 version\n3 protocol_version\n4 list_commands\n5 boardsize 9\n6 clear_board\n7 "
      "komi 7\n"
      "8 play B E5\n9 play W C3\n10 lz-analyze b 50\n\n11 genmove b\n12 quit\n";
  std::ifstream golden(ARBOR_GOLDEN_DIR "/sabaki_session.out", std::ios::binary);
  ASSERT_TRUE(golden) << "missing golden file";
  std::ostringstream want;
  want << golden.rdbuf();
  EXPECT_EQ(session(input), want.str());
}

TEST(Gtp, EndOfInputInTheMiddleOfACommandEndsCleanly) {
  EXPECT_EQ(session("boardsize 9\nplay b"), "=\n\n? syntax error: play COLOR VERTEX\n\n");
  EXPECT_EQ(session(""), "");
}

TEST(Gtp, HugeAndBinaryLinesGetErrors) {
  auto e = make_engine();
  EXPECT_EQ(e.handle_line(std::string(10 << 20, 'a')), "? unknown command\n\n");
  EXPECT_EQ(e.handle_line(std::string("pl\x00\x01\x02"
                                      "ay b e5",
                                      12)),
            "=\n\n");  // control bytes are dropped
  EXPECT_EQ(e.handle_line("play b \xff\xfe"), "? invalid vertex\n\n");
}

TEST(Gtp, FuzzedCommandStreamsGetWellFormedReplies) {
#ifdef NDEBUG
  constexpr int kCommands = 200000;
#else
  constexpr int kCommands = 100000;
#endif
  auto e = make_engine();
  Rng rng(99);
  const auto commands = gtp::known_commands();
  const std::vector<std::string> words = {
      "b",  "w",  "black", "white", "pass", "A1", "e5",     "T19", "j9", "I5", "0",          "9",
      "19", "-3", "7.5",   "nan",   "1e9",  "",   "resign", "#",   "\t", "x",  "99999999999"};
  const std::regex reply(R"(^[=?][0-9]*( [^\n]*)?\n([^\n]+\n)*\n$)");
  int errors = 0;
  for (int i = 0; i < kCommands; ++i) {
    std::string line;
    if (rng.uniform(8) == 0) line = std::to_string(rng.uniform(1000)) + " ";
    std::string cmd = commands[rng.uniform(static_cast<std::uint32_t>(commands.size()))];
    // Commands that write files or think for long are kept out of the fuzz.
    if (cmd == "printsgf" || cmd == "loadsgf" || cmd == "quit" || cmd == "arbor-visits" ||
        cmd.find("analyze") != std::string::npos)
      cmd = "showboard";
    if (cmd == "final_score" || cmd == "final_status_list" || cmd == "arbor-ownership") {
      if (rng.uniform(50) != 0) cmd = "play";
    }
    line += cmd;
    const int n = static_cast<int>(rng.uniform(4));
    for (int k = 0; k < n; ++k)
      line += " " + words[rng.uniform(static_cast<std::uint32_t>(words.size()))];
    // Mutations: a random byte changed, cut short, or doubled.
    if (rng.uniform(4) == 0 && !line.empty())
      line[rng.uniform(static_cast<std::uint32_t>(line.size()))] =
          static_cast<char>(rng.uniform(256));
    if (rng.uniform(8) == 0) line.resize(rng.uniform(static_cast<std::uint32_t>(line.size() + 1)));
    if (rng.uniform(16) == 0) line += line;
    bool quit = false;
    const std::string r = e.handle_line(line, &quit);
    if (r.empty()) continue;
    ASSERT_TRUE(std::regex_match(r, reply)) << "input: " << line << "\nreply: " << r;
    errors += r[0] == '?';
    ASSERT_TRUE(e.state().board().is_consistent()) << line;
    ASSERT_FALSE(quit);
  }
  EXPECT_GT(errors, kCommands / 20);
  EXPECT_LT(errors, kCommands);
}

}  // namespace
}  // namespace arbor
