#include "cli/stratego_match.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/match_stats.h"
#include "cli/stratego_players.h"
#include "cli/zero_run.h"
#include "selfplay/store.h"

namespace arbor::cli {
namespace {

int positive_number(const std::string& spec, const std::string& key, const std::string& text) {
  int n = 0;
  try {
    std::size_t used = 0;
    n = std::stoi(text, &used);
    if (used != text.size()) n = 0;
  } catch (const std::exception&) {
    n = 0;
  }
  if (n < 1) throw ConfigError("bot '" + spec + "': " + key + " must be a positive number");
  return n;
}

// A real number, or NaN when the text is none (which every bound refuses).
double real_number(const std::string& text) {
  try {
    return std::stod(text);
  } catch (const std::exception&) {
    return std::nan("");
  }
}

// A seat at the table: a bot handed its observation, or the oracle handed
// the state.
class Seat {
 public:
  explicit Seat(const StrategoBotSettings& s) {
    if (s.kind == "oracle")
      oracle_ = std::make_unique<OracleStrategoBot>(s);
    else
      bot_ = make_stratego_bot(s);
  }
  Action choose(const stratego::State& state) {
    return oracle_ ? oracle_->choose(state) : bot_->choose(state.observation(state.to_move()));
  }
  std::vector<std::pair<Action, int>> last_visits() const {
    return bot_ ? bot_->last_visits() : std::vector<std::pair<Action, int>>{};
  }
  double last_root_value() const { return bot_ ? bot_->last_root_value() : 0.0; }

 private:
  std::unique_ptr<StrategoBot> bot_;
  std::unique_ptr<OracleStrategoBot> oracle_;
};

// KIND (a bot, or the oracle), KIND:PLAYOUTS, or KIND:key=value,key=value
// with the keys playouts, ms (a search's milliseconds a move in place of
// playouts), deals (PIMC's determinizations), depth (playout
// plies before the material value), rollout (captures or random), c (UCB1's
// exploration; isnet: c_puct), opponent (sighted or blind: whether
// SO-ISMCTS's opponent chooses knowing the piece it moves), stillness and
// model (isnet and net: the weight file), lambda (isnet: the share of a
// rollout in a leaf's value), fpu (isnet: an untried move's value below its
// parent's), odeals (isnet: the deals an opponent's node is evaluated on
// before it grows), explore (ismcts, isnet: the first plies whose
// move is drawn by the root visits) and noise (isnet: the root's Dirichlet
// share), the last two for self-play, and belief (pimc, ismcts, isnet: a
// conduct belief's table, `arbor belief-train`).
StrategoBotSettings bot_of(const std::string& spec, int playouts, std::uint64_t seed,
                           stratego::State::Setups setups) {
  StrategoBotSettings s;
  s.setups = setups;
  const auto colon = spec.find(':');
  s.kind = spec.substr(0, colon);
  s.playouts = playouts;
  s.seed = seed;
  if (colon != std::string::npos) {
    const std::string rest = spec.substr(colon + 1);
    if (rest.find('=') == std::string::npos) {
      s.playouts = positive_number(spec, "the budget after ':'", rest);
    } else {
      std::size_t start = 0;
      while (start <= rest.size()) {
        const auto comma = std::min(rest.find(',', start), rest.size());
        const std::string item = rest.substr(start, comma - start);
        const auto eq = item.find('=');
        if (eq == std::string::npos)
          throw ConfigError("bot '" + spec + "': '" + item + "' is not key=value");
        const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
        if (key == "playouts") {
          s.playouts = positive_number(spec, key, value);
        } else if (key == "deals") {
          s.determinizations = positive_number(spec, key, value);
        } else if (key == "depth") {
          s.rollout_depth = value == "0" ? 0 : positive_number(spec, key, value);
        } else if (key == "rollout") {
          if (value != "captures" && value != "random")
            throw ConfigError("bot '" + spec + "': rollout is captures or random");
          s.informed_rollouts = value == "captures";
        } else if (key == "opponent") {
          if (value != "sighted" && value != "blind")
            throw ConfigError("bot '" + spec + "': opponent is sighted or blind");
          s.sighted_opponent = value == "sighted";
        } else if (key == "stillness") {
          s.stillness = real_number(value);
          if (!(s.stillness >= 0))
            throw ConfigError("bot '" + spec + "': stillness must be a number >= 0");
        } else if (key == "ms") {
          s.seconds = positive_number(spec, key, value) / 1000.0;
        } else if (key == "lambda") {
          s.lambda = real_number(value);
          if (!(s.lambda >= 0 && s.lambda <= 1))
            throw ConfigError("bot '" + spec + "': lambda is a number in [0, 1]");
        } else if (key == "fpu") {
          s.fpu_reduction = real_number(value);
          if (!(s.fpu_reduction >= 0 && s.fpu_reduction <= 2))
            throw ConfigError("bot '" + spec + "': fpu is a number in [0, 2]");
        } else if (key == "odeals") {
          s.opponent_deals = positive_number(spec, key, value);
        } else if (key == "model") {
          if (value.empty()) throw ConfigError("bot '" + spec + "': model is a weight file");
          s.model = value;
        } else if (key == "belief") {
          if (value.empty()) throw ConfigError("bot '" + spec + "': belief is a table file");
          s.belief = value;
        } else if (key == "explore") {
          s.explore_plies = value == "0" ? 0 : positive_number(spec, key, value);
        } else if (key == "noise") {
          s.root_noise = real_number(value);
          if (!(s.root_noise >= 0 && s.root_noise <= 1))
            throw ConfigError("bot '" + spec + "': noise is a number in [0, 1]");
        } else if (key == "c") {
          s.c_uct = real_number(value);
          if (!(s.c_uct > 0)) throw ConfigError("bot '" + spec + "': c must be a positive number");
        } else {
          throw ConfigError("bot '" + spec + "': no option '" + key +
                            "' (playouts, ms, deals, depth, rollout, c, opponent, stillness, "
                            "model, lambda, fpu, odeals, belief, explore, noise)");
        }
        start = comma + 1;
      }
    }
  }
  Seat{s};  // refuses an unknown kind before any game
  return s;
}

// A searching bot's root visits as a stored policy: the share of each
// visited move.
std::vector<std::pair<int, float>> policy_of(const std::vector<std::pair<Action, int>>& visits) {
  double total = 0;
  for (const auto& [a, n] : visits) total += n;
  std::vector<std::pair<int, float>> out;
  for (const auto& [a, n] : visits)
    if (n > 0) out.push_back({a, static_cast<float>(n / total)});
  return out;
}

}  // namespace

double run_stratego_match(const StrategoMatchConfig& cfg) {
  double a_points = 0;
  int wins = 0, losses = 0, draws = 0;
  const auto setups =
      cfg.guarded_setups ? stratego::State::Setups::kGuarded : stratego::State::Setups::kUniform;
  std::unique_ptr<selfplay::Store> store;
  if (!cfg.store.empty()) {
    if (!cfg.guarded_setups)
      throw ConfigError(
          "store: Stratego's stored games are played on guarded setups (--setups "
          "guarded), which the trainer deals again from each game's seed");
    store = open_run(cfg.store, GameChoice{"stratego"});
  }
  for (int g = 0; g < cfg.games; ++g) {
    // Games 2k and 2k + 1 share the armies; the bots trade sides.
    const std::uint64_t setup_seed = cfg.seed * 1'000'003 + static_cast<std::uint64_t>(g / 2);
    Rng setup(setup_seed);
    stratego::State state = stratego::State::random(setup, setups);
    if (store) ARBOR_CHECK(state == stratego_game_start(setup_seed));
    const bool a_red = g % 2 == 0;
    Seat a(bot_of(cfg.a, cfg.playouts, cfg.seed * 7 + static_cast<std::uint64_t>(g), setups));
    Seat b(bot_of(cfg.b, cfg.playouts, cfg.seed * 11 + static_cast<std::uint64_t>(g), setups));
    Seat* seat[2] = {a_red ? &a : &b, a_red ? &b : &a};
    selfplay::GameRecord record;
    const auto start = std::chrono::steady_clock::now();
    while (!state.is_terminal()) {
      Seat& mover = *seat[state.to_move()];
      const Action m = mover.choose(state);
      ARBOR_CHECK(state.is_legal(m));
      if (store) {
        if (auto policy = policy_of(mover.last_visits()); !policy.empty())
          record.samples.push_back({state.ply(), std::move(policy), 0.0f, state.to_move(),
                                    static_cast<float>(mover.last_root_value())});
        record.moves.push_back(m);
      }
      state.apply(m);
    }
    if (store) {
      for (selfplay::SampleRecord& sample : record.samples)
        sample.z = state.winner() < 0 ? 0.0f : state.winner() == sample.to_move ? 1.0f : -1.0f;
      record.seed = setup_seed;
      record.worker = cfg.worker;
      record.result = state.winner() < 0 ? 0.0f : state.winner() == 0 ? 1.0f : -1.0f;
      record.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      record.source = selfplay::kStrategoSource;
      store->add_game(record);
    }
    const int a_seat = a_red ? 0 : 1;
    const char* outcome = "draws";
    if (state.winner() < 0) {
      ++draws;
      a_points += 0.5;
    } else if (state.winner() == a_seat) {
      ++wins;
      a_points += 1;
      outcome = "wins";
    } else {
      ++losses;
      outcome = "loses";
    }
    std::printf("game %d: a is %s, %s in %d plies (a %s)\n", g + 1, a_red ? "Red" : "Blue",
                state.winner() < 0
                    ? "draw"
                    : (stratego::State::player_name(state.winner()) + " wins").c_str(),
                state.ply(), outcome);
    std::fflush(stdout);
  }
  const auto [lo, hi] = wilson(a_points, cfg.games);
  std::printf(
      "a (%s) against b (%s): +%d -%d =%d, score %.1f of %d: %.1f%% [%.1f%%, %.1f%%] (95%%)\n",
      cfg.a.c_str(), cfg.b.c_str(), wins, losses, draws, a_points, cfg.games,
      100.0 * a_points / cfg.games, 100.0 * lo, 100.0 * hi);
  return a_points / cfg.games;
}

}  // namespace arbor::cli
