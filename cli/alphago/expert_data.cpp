// The AlphaGo pipeline's expert data, stored like self-play games (source
// "expert" or "sgf"), each expert move a sample whose policy is that move
// alone and whose z is the game's result for the mover:
//   arbor expert-games --db run.sqlite --engine "gnugo --mode gtp --seed {game}" --games N
//   arbor import-sgf   --db run.sqlite --path DIR
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/alphago/run.h"
#include "gtp/sgf.h"

namespace arbor::cli {
namespace alphago {
namespace {

struct ExpertGamesConfig {
  std::string engine = "/usr/games/gnugo --mode gtp --level {level} --seed {game}";
  std::string levels = "10";
  int games = 10;
  int random_moves = 4;
  double move_timeout = 60.0;
  std::string sgf_dir;
};

void bind_expert_games(Options& o, ExpertGamesConfig& c) {
  o.add("engine", &c.engine,
        "The expert's GTP command line; {game} and {level} are replaced per game");
  o.add("levels", &c.levels, "Levels for {level}, used in turn (e.g. 8,9,10)");
  o.add("games", &c.games, "Games to add", 1, 10'000'000);
  o.add("random-moves", &c.random_moves, "Random opening moves before the expert plays", 0, 100);
  o.add("move-timeout", &c.move_timeout, "Seconds the engine may take for one answer", 0.1, 1e5);
  o.add("sgf-dir", &c.sgf_dir, "Also write each game as SGF here");
}

struct ImportSgfConfig {
  std::string path;
};

void bind_import_sgf(Options& o, ImportSgfConfig& c) {
  o.add("path", &c.path, "An SGF file or a directory searched for *.sgf");
}

// "{game}" and "{level}" in the engine's command line, per game.
std::string engine_line(std::string command, std::int64_t game, int level) {
  const auto put = [&](const std::string& key, const std::string& value) {
    for (std::size_t pos; (pos = command.find(key)) != std::string::npos;)
      command.replace(pos, key.size(), value);
  };
  put("{game}", std::to_string(game));
  put("{level}", std::to_string(level));
  return command;
}

std::vector<int> parse_levels(const std::string& text) {
  std::vector<int> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      const int level = std::stoi(item, &used);
      if (used != item.size() || level < 0 || level > 100) throw std::invalid_argument(item);
      out.push_back(level);
    } catch (const std::exception&) {
      throw ConfigError("levels: '" + item + "' is not a level 0..100");
    }
  }
  if (out.empty()) throw ConfigError("levels: at least one level is needed");
  return out;
}

// +1 when Black won, -1 when White did, 0 for a draw or no result, from
// an SGF RE or a GTP final_score ("B+3.5", "W+R", "0", "Draw").
float result_of(const std::string& text) {
  if (text.size() >= 2 && text[1] == '+') {
    if (text[0] == 'B' || text[0] == 'b') return 1.0f;
    if (text[0] == 'W' || text[0] == 'w') return -1.0f;
  }
  return 0.0f;
}

// The game record of a finished game: every move from `first_expert_ply`
// on is a sample of the expert's choice.
selfplay::GameRecord expert_record(const std::vector<int>& moves, int first_expert_ply,
                                   float result, const std::string& source,
                                   const std::string& worker, std::uint64_t seed, double seconds) {
  selfplay::GameRecord g;
  g.source = source;
  g.worker = worker;
  g.seed = seed;
  g.result = result;
  g.moves = moves;
  g.seconds = seconds;
  for (int ply = first_expert_ply; ply < static_cast<int>(moves.size()); ++ply) {
    selfplay::SampleRecord s;
    s.ply = ply;
    s.to_move = ply % 2;
    s.z = s.to_move == 0 ? result : -result;
    s.policy = {{moves[static_cast<std::size_t>(ply)], 1.0f}};
    g.samples.push_back(std::move(s));
  }
  return g;
}

// One game of the engine against itself after `random_moves` uniformly
// random opening moves (no passes) of Arbor's choosing. Throws
// gtp::EngineFailure when the engine fails; nothing is stored then.
selfplay::GameRecord play_expert_game(const ExpertGamesConfig& c, const go::State& start,
                                      const std::string& command, std::uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  gtp::GtpClient engine(command);
  const go::Rules rules = start.rules();
  for (const std::string& cmd :
       {"boardsize " + std::to_string(start.size()), std::string("clear_board"),
        "komi " + std::to_string(rules.komi)}) {
    const auto r = engine.send(cmd, c.move_timeout);
    if (!r.ok) throw gtp::EngineFailure("refused '" + cmd + "': " + r.text);
  }
  go::State state = start;
  std::vector<int> moves;
  Rng rng(seed);
  const char* colours[2] = {"b", "w"};
  for (int i = 0; i < c.random_moves && !state.is_terminal(); ++i) {
    ActionList legal;
    state.legal_actions(legal);
    ActionList placements;
    for (Action a : legal)
      if (state.point_of(a) != go::kNoPoint) placements.push_back(a);
    if (placements.empty()) break;
    const Action a = placements[rng.uniform(static_cast<std::uint32_t>(placements.size()))];
    const int colour = state.to_move();
    const auto r = engine.send(
        std::string("play ") + colours[colour] + " " + state.action_to_string(a), c.move_timeout);
    if (!r.ok) throw gtp::EngineFailure("refused the legal move " + state.action_to_string(a));
    state.apply(a);
    moves.push_back(a);
  }
  const int first_expert_ply = static_cast<int>(moves.size());
  float result = 0;
  bool resigned = false;
  while (!state.is_terminal()) {
    const int colour = state.to_move();
    const auto r = engine.send(std::string("genmove ") + colours[colour], c.move_timeout);
    if (!r.ok) throw gtp::EngineFailure("failed genmove: " + r.text);
    std::string answer = r.text;
    for (char& ch : answer) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (answer == "resign") {
      result = colour == 0 ? -1.0f : 1.0f;
      resigned = true;
      break;
    }
    const auto action = state.parse_action(answer);
    if (!action || !state.is_legal(*action))
      throw gtp::EngineFailure("played an illegal move '" + r.text + "'");
    state.apply(*action);
    moves.push_back(*action);
  }
  if (!resigned) {
    // The expert's own count settles dead stones; Arbor's area count of
    // the board as it stands is the fallback.
    const auto score = engine.send("final_score", c.move_timeout);
    result = score.ok ? result_of(score.text) : (state.score() > 0 ? 1.0f : -1.0f);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return expert_record(moves, first_expert_ply, result, selfplay::kExpertSource, command, seed,
                       seconds);
}

void write_sgf(const ExpertGamesConfig& c, const go::State& start, const selfplay::GameRecord& g,
               std::int64_t id) {
  if (c.sgf_dir.empty()) return;
  std::filesystem::create_directories(c.sgf_dir);
  go::State s = start;
  for (int m : g.moves) s.apply(static_cast<Action>(m));
  const std::string result = g.result > 0 ? "B+" : g.result < 0 ? "W+" : "0";
  std::ofstream(std::filesystem::path(c.sgf_dir) / ("expert-" + std::to_string(id) + ".sgf"))
      << sgf::write_go(sgf::record_of(s, g.worker, g.worker, result));
}

int expert_games(selfplay::Store& store, const Run& run, const ExpertGamesConfig& c) {
  const go::State start = start_of(run);
  const std::vector<int> levels = parse_levels(c.levels);
  // Numbered on from the games already stored, so a resumed run plays new
  // seeds instead of repeating old games.
  const std::int64_t done = store.game_count(selfplay::kExpertSource);
  int stored = 0, failed_in_a_row = 0;
  std::int64_t samples = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t k = done; k < done + c.games; ++k) {
    const int level =
        levels[static_cast<std::size_t>(k % static_cast<std::int64_t>(levels.size()))];
    const std::string command = engine_line(c.engine, k + 1, level);
    const std::uint64_t seed =
        static_cast<std::uint64_t>(run.seed) * 1'000'003ULL + static_cast<std::uint64_t>(k);
    try {
      const selfplay::GameRecord g = play_expert_game(c, start, command, seed);
      const std::int64_t id = store.add_game(g);
      write_sgf(c, start, g, id);
      ++stored;
      samples += static_cast<std::int64_t>(g.samples.size());
      failed_in_a_row = 0;
      std::printf("expert game %lld: %zu moves, %s, level %d\n", static_cast<long long>(k + 1),
                  g.moves.size(),
                  g.result > 0   ? "B+"
                  : g.result < 0 ? "W+"
                                 : "draw",
                  level);
      std::fflush(stdout);
    } catch (const gtp::EngineFailure& e) {
      std::fprintf(stderr, "arbor expert-games: game %lld not stored: %s\n",
                   static_cast<long long>(k + 1), e.what());
      if (++failed_in_a_row == 3)
        throw gtp::EngineFailure("three games in a row failed; is '" + command + "' a GTP engine?");
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "expert-games: %d games, %lld samples stored in %.1f s; the store has %lld expert "
      "games\n",
      stored, static_cast<long long>(samples), seconds,
      static_cast<long long>(store.game_count(selfplay::kExpertSource)));
  return 0;
}

// Every .sgf file under `path` (or `path` itself): games of the store's
// size from an empty board are stored; the rest are counted with a reason.
int import_sgf(selfplay::Store& store, const Run& run, const ImportSgfConfig& c) {
  namespace fs = std::filesystem;
  const go::State start = start_of(run);
  std::vector<fs::path> files;
  std::error_code ec;
  if (fs::is_directory(c.path, ec)) {
    for (const auto& e : fs::recursive_directory_iterator(c.path, ec))
      if (e.is_regular_file() && e.path().extension() == ".sgf") files.push_back(e.path());
    std::sort(files.begin(), files.end());
  } else if (fs::is_regular_file(c.path, ec)) {
    files.push_back(c.path);
  } else {
    throw ConfigError("path: " + c.path + " is neither an SGF file nor a directory");
  }
  int imported = 0, duplicates = 0, other_size = 0, setup = 0, broken = 0;
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    try {
      const sgf::GoRecord record = sgf::read_go(text.str());
      if (record.size != run.size) {
        ++other_size;
        continue;
      }
      if (!record.setup.empty() || record.handicap > 0) {
        ++setup;  // the trainer replays samples from an empty board
        continue;
      }
      // One replay checks every move, under the store's rules.
      go::State s = start;
      std::vector<int> moves;
      for (std::size_t i = 0; i < record.moves.size(); ++i) {
        const Action a = s.action_of(record.moves[i].point);
        if (s.is_terminal() || !s.is_legal(a))
          throw sgf::SgfError(i < record.move_offsets.size() ? record.move_offsets[i] : 0,
                              "move " + std::to_string(i + 1) + " is illegal");
        s.apply(a);
        moves.push_back(a);
      }
      if (store.has_game(selfplay::kSgfSource, moves)) {
        ++duplicates;
        continue;
      }
      store.add_game(expert_record(moves, 0, result_of(record.result), selfplay::kSgfSource,
                                   file.filename().string(), 0, 0.0));
      ++imported;
    } catch (const sgf::SgfError& e) {
      std::fprintf(stderr, "arbor import-sgf: %s: %s\n", file.string().c_str(), e.what());
      ++broken;
    }
  }
  std::printf(
      "import-sgf: %d games imported from %zu files; skipped %d already stored, %d of another "
      "size, %d with setup stones or handicap, %d unreadable\n",
      imported, files.size(), duplicates, other_size, setup, broken);
  return 0;
}

}  // namespace
}  // namespace alphago

Command add_expert_games_command(CLI::App& parent) {
  return alphago::command(
      parent, "expert-games",
      "AlphaGo's supervised data: a GTP engine (GNU Go) plays itself; every move stored",
      alphago::bind_expert_games, alphago::expert_games);
}

Command add_import_sgf_command(CLI::App& parent) {
  return alphago::command(parent, "import-sgf",
                          "Store the games of an SGF collection as expert data",
                          alphago::bind_import_sgf, alphago::import_sgf);
}

}  // namespace arbor::cli
