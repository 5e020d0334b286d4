#include "cli/report.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "cli/game_choice.h"
#include "cli/options.h"
#include "cli/zero_run.h"
#include "core/svg_chart.h"
#include "engine/batching_evaluator.h"
#include "nn/inference.h"
#include "selfplay/arena.h"

namespace arbor::cli {
namespace {

struct Score {
  int wins = 0, losses = 0, draws = 0;
  int games() const { return wins + losses + draws; }
  double mean() const { return games() ? (wins + 0.5 * draws) / games() : 0.0; }
  // The Wilson score interval at 95%, draws counting half.
  std::pair<double, double> interval() const {
    const double n = games();
    if (n == 0) return {0, 1};
    const double z = 1.959964, p = mean();
    const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
    const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n);
    return {centre - half, centre + half};
  }
};

// The generations to measure: at most `k`, evenly spread, first and last kept.
std::vector<std::size_t> spread(std::size_t n, int k) {
  std::vector<std::size_t> out;
  if (n == 0) return out;
  const std::size_t m = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(2, k)));
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t g = m == 1 ? 0 : i * (n - 1) / (m - 1);
    if (out.empty() || out.back() != g) out.push_back(g);
  }
  return out;
}

template <Game S>
using NetEval = BatchingEvaluator<S, nn::InferenceNet>;

struct NetPlayer {
  explicit NetPlayer(const nn::LoadedNet& loaded)
      : inf(std::make_unique<nn::InferenceNet>(*loaded.net, 1)),
        queue(std::make_shared<BatchQueue<nn::InferenceNet>>(
            *inf, BatchingConfig{1, std::chrono::microseconds(0), false})) {}
  std::unique_ptr<nn::InferenceNet> inf;
  std::shared_ptr<BatchQueue<nn::InferenceNet>> queue;
};

std::string percent(double v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100 * v);
  return buf;
}

std::string score_text(const Score& s) {
  const auto [lo, hi] = s.interval();
  return percent(s.mean()) + " (" + percent(lo) + "-" + percent(hi) + "; +" +
         std::to_string(s.wins) + " -" + std::to_string(s.losses) + " =" + std::to_string(s.draws) +
         ")";
}

std::string write_page(const std::filesystem::path& dir, const std::string& text) {
  const std::string page = (dir / "report.md").string();
  std::ofstream f(page, std::ios::trunc);
  f << text;
  if (!f.flush()) throw selfplay::StoreError(page + ": cannot write the report");
  return page;
}

template <Game S>
std::string report(selfplay::Store& store, const selfplay::RunInfo& run, const ReportConfig& c,
                   const S& start) {
  std::filesystem::path dir = c.out;
  if (dir.empty()) {
    // Beside a SQLite store; in the current directory for a server's.
    const std::string name = selfplay::store_name(c.db) + "-report";
    dir = selfplay::is_postgres_location(c.db) ? std::filesystem::current_path() / name
                                               : std::filesystem::path(c.db).parent_path() / name;
  }
  std::filesystem::create_directories(dir);
  const auto models = store.models();
  const auto logs = store.training_logs();
  const auto gates = store.gate_results();
  const auto best = store.best_model();

  std::ostringstream md;
  md << "# Training run "
     << (selfplay::is_postgres_location(c.db) ? c.db
                                              : std::filesystem::path(c.db).filename().string())
     << "\n\n";
  md << "Game " << run.game << (run.rules.empty() ? "" : " (" + run.rules + ")") << "; "
     << store.game_count() << " self-play games, " << store.sample_count() << " samples, "
     << models.size() << " generations, best generation "
     << (best ? std::to_string(best->generation) : "none") << ".\n\n";

  // Losses per step.
  Chart loss;
  loss.title = "Training loss";
  loss.x_label = "optimizer step";
  loss.y_label = "loss";
  ChartSeries policy{"policy", {}, {}, {}, {}, false}, value{"value", {}, {}, {}, {}, false},
      l2{"L2 term", {}, {}, {}, {}, false};
  for (const auto& l : logs) {
    policy.x.push_back(static_cast<double>(l.step));
    policy.y.push_back(l.policy);
    value.x.push_back(static_cast<double>(l.step));
    value.y.push_back(l.value);
    l2.x.push_back(static_cast<double>(l.step));
    l2.y.push_back(l.l2);
  }
  loss.series = {policy, value, l2};
  write_svg((dir / "loss.svg").string(), loss);
  md << "## Training\n\n![loss per step](loss.svg)\n\n";
  if (!logs.empty())
    md << "Last logged step " << logs.back().step << ": policy " << logs.back().policy << ", value "
       << logs.back().value << ", L2 " << logs.back().l2 << ", learning rate " << logs.back().lr
       << ".\n\n";

  md << "## Gating\n\n";
  if (gates.empty())
    md << "No gating games yet.\n\n";
  else {
    md << "| candidate | best | wins | losses | draws | promoted |\n|---|---|---|---|---|---|\n";
    std::map<std::int64_t, int> generation_of;
    for (const auto& m : models) generation_of[m.id] = m.generation;
    for (const auto& g : gates)
      md << "| " << generation_of[g.candidate] << " | " << generation_of[g.best] << " | " << g.wins
         << " | " << g.losses << " | " << g.draws << " | " << (g.promoted ? "yes" : "no") << " |\n";
    md << "\n";
  }

  // Strength: each measured generation against the first and against UCT.
  if (c.games == 0) {
    md << "## Strength\n\nNot measured (0 games a pairing asked for).\n";
    std::filesystem::remove(dir / "strength.svg");  // a stale chart would pass for this run's
    return write_page(dir, md.str());
  }
  std::vector<std::pair<int, nn::LoadedNet>> nets;
  for (std::size_t i : spread(models.size(), c.max_generations)) {
    try {
      nets.emplace_back(models[i].generation, load_model(store, models[i], start).net);
    } catch (const nn::NnError& e) {
      md << "Generation " << models[i].generation << " is left out: " << e.what() << "\n\n";
    }
  }
  ChartSeries vs_first{
      "vs generation " + (nets.empty() ? std::string("0") : std::to_string(nets.front().first)),
      {},
      {},
      {},
      {},
      true};
  ChartSeries vs_uct{"vs UCT " + std::to_string(c.uct_playouts), {}, {}, {}, {}, true};
  md << "## Strength\n\nEach generation's net (PUCT, " << c.visits << " visits a move) over "
     << c.games
     << " games per pairing, colours alternating, the first two moves sampled; score with its 95% "
        "Wilson interval.\n\n![score per generation](strength.svg)\n\n"
     << "| generation | vs the first | vs UCT with " << c.uct_playouts
     << " rollouts |\n|---|---|---|\n";
  if (!nets.empty()) {
    NetPlayer first(nets.front().second);
    const SearchConfig puct = noiseless_search_of(c.search);
    SearchConfig uct;
    uct.rule = SelectionRule::kUcb1;
    uct.threads = 1;
    uct.max_memory = std::size_t{512} << 20;
    for (const auto& [generation, net] : nets) {
      NetPlayer player(net);
      Score a, b;
      for (int k = 0; k < c.games; ++k) {
        const auto seed = static_cast<std::uint64_t>(c.seed) * 1'000'003 +
                          static_cast<std::uint64_t>(generation) * 10'007 +
                          static_cast<std::uint64_t>(k);
        const float r1 = selfplay::arena_game(start, NetEval<S>(player.queue, true), puct, c.visits,
                                              NetEval<S>(first.queue, true), puct, c.visits, 2,
                                              k % 2 == 0, seed);
        (r1 > 0 ? a.wins : r1 < 0 ? a.losses : a.draws)++;
        const float r2 = selfplay::arena_game(start, NetEval<S>(player.queue, true), puct, c.visits,
                                              RolloutEvaluator{}, uct, c.uct_playouts, 2,
                                              k % 2 == 0, seed ^ 0x5bd1e995u);
        (r2 > 0 ? b.wins : r2 < 0 ? b.losses : b.draws)++;
      }
      for (auto [series, score] : {std::pair{&vs_first, a}, std::pair{&vs_uct, b}}) {
        series->x.push_back(generation);
        series->y.push_back(score.mean());
        series->low.push_back(score.interval().first);
        series->high.push_back(score.interval().second);
      }
      md << "| " << generation << " | " << score_text(a) << " | " << score_text(b) << " |\n";
      std::fprintf(stderr, "report: generation %d measured\n", generation);
    }
  }
  Chart strength;
  strength.title = "Score of each generation";
  strength.x_label = "generation";
  strength.y_label = "score (wins + draws / 2)";
  strength.y_low = 0;
  strength.y_high = 1;
  strength.series = {vs_first, vs_uct};
  write_svg((dir / "strength.svg").string(), strength);
  return write_page(dir, md.str());
}

}  // namespace

std::string write_report(const ReportConfig& c) {
  if (c.db.empty())
    throw ConfigError("db: a store (a SQLite file or a postgresql:// URI) is required");
  if (!selfplay::is_postgres_location(c.db) && !std::filesystem::exists(c.db))
    throw selfplay::StoreError(c.db + ": no such store");
  auto store = selfplay::open_store_read_only(c.db);
  const auto run = store->run();
  if (!run) throw selfplay::StoreError(c.db + ": the store holds no run yet");
  const auto choice = parse_rules(run->game, run->rules);
  if (!choice)
    throw selfplay::StoreError(c.db + ": a run of '" + run->game + " " + run->rules +
                               "', which this build cannot replay");
  try {
    return with_game<ZeroGames>(
        *choice, [&](const auto& start) -> std::string { return report(*store, *run, c, start); });
  } catch (const ConfigError& e) {
    throw selfplay::StoreError(c.db + ": " + e.what());
  }
}

Command add_report_command(CLI::App& parent) {
  CLI::App* app = add_subcommand(
      parent, "report", "A run's report: losses, gating, strength per generation (Markdown + SVG)");
  auto cfg = std::make_shared<ReportConfig>();
  auto opts = std::make_shared<Options>(*app);
  opts->add("db", &cfg->db, "The run's store: a SQLite file or a postgresql:// URI");
  opts->add("out", &cfg->out, "Folder of the report (default: <db stem>-report)");
  opts->add("games", &cfg->games, "Games per pairing", 0, 100000);
  opts->add("visits", &cfg->visits, "The nets' visits per move", 1, 1'000'000);
  opts->add("uct-playouts", &cfg->uct_playouts, "Playouts per move of the UCT baseline", 1,
            100'000'000);
  opts->add("max-generations", &cfg->max_generations, "Generations measured, evenly spread", 2,
            100000);
  opts->add("seed", &cfg->seed, "Seed of the games", 0, std::numeric_limits<std::int64_t>::max());
  add_search_options(*opts, cfg->search, "", kKnobsPuct | kKnobsExpand | kKnobsMemory | kKnobsRoot);
  return {app, [=] {
            opts->resolve();
            if (opts->print_config_if_requested()) return 0;
            try {
              std::printf("report: %s\n", write_report(*cfg).c_str());
              return 0;
            } catch (const selfplay::StoreError& e) {
              std::fprintf(stderr, "arbor report: error: %s\n", e.what());
            } catch (const nn::NnError& e) {
              std::fprintf(stderr, "arbor report: error: %s\n", e.what());
            } catch (const std::runtime_error& e) {
              std::fprintf(stderr, "arbor report: error: %s\n", e.what());
            }
            return 1;
          }};
}

}  // namespace arbor::cli
