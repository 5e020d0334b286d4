// The one owner of a search tree across a game. Every front end that puts a
// search at the board (play, duel, gtp, gomocup) and the gating arenas play
// through it: it keeps the subtree of the move played and of the
// opponent's reply, applies SearchLimits (in slices when a caller reports
// progress), and says what the last move's search did.
//
// Thread-safety: one caller thread; the search inside uses
// config.threads workers.
#pragma once

#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "engine/mcts.h"

namespace arbor {

template <Game S, Evaluator<S> E>
class SearchPlayer {
 public:
  // `keep_alive` holds what the evaluator points into (nets, their queue);
  // it is destroyed after the tree.
  SearchPlayer(const SearchConfig& config, E evaluator,
               std::shared_ptr<const void> keep_alive = nullptr)
      : keep_alive_(std::move(keep_alive)), mcts_(config, std::move(evaluator)) {}

  // A fresh tree at `state`.
  void restart(const S& state) {
    mcts_.set_root(state);
    synced_ = true;
  }

  // Keeps the tree when it already stands at `state`, else starts afresh.
  void sync(const S& state) {
    if (!synced_ || !(mcts_.root_state().hash() == state.hash())) restart(state);
  }

  // The tree walks `played` (the moves since its root, in order) while each
  // is legal, and is kept when that leads to `state`; else it starts afresh.
  void follow(const S& state, std::span<const Action> played) {
    bool reuse = synced_;
    for (std::size_t i = 0; reuse && i < played.size(); ++i) {
      reuse = mcts_.root_state().is_legal(played[i]);
      if (reuse) mcts_.advance(played[i]);
    }
    if (!reuse || !(mcts_.root_state().hash() == state.hash())) restart(state);
  }

  // The next sync or follow starts afresh (a new game at the same board).
  void forget() { synced_ = false; }

  // `action` was played at `before` (by either side): the tree follows it
  // when it stands at `before`; otherwise the next sync starts afresh.
  void observe(const S& before, Action action) {
    if (synced_ && mcts_.root_state().hash() == before.hash()) {
      mcts_.advance(action);
    } else {
      synced_ = false;
    }
  }

  // Searches from the root within `limits` (after sync, follow or restart).
  const SearchSummary& search(const SearchLimits& limits) {
    last_ = mcts_.search(limits);
    return last_;
  }
  const SearchSummary& search(int playouts) {
    last_ = mcts_.search(playouts);
    return last_;
  }

  // Reports what a search is finding: false stops it.
  using Progress = std::function<bool(const SearchSummary&)>;

  // The search for a move that a caller watches: slices of at most
  // kSliceSeconds, each reported to `progress`, until `limits` are spent
  // (their playouts and seconds count over all slices), the root is
  // proven, or `progress` says stop. With `until_stopped` only `progress`
  // ends it. The summary's playouts and seconds are the move's totals.
  const SearchSummary& search(const SearchLimits& limits, const Progress& progress,
                              bool until_stopped) {
    static constexpr double kSliceSeconds = 0.1;
    const auto start = std::chrono::steady_clock::now();
    const auto elapsed = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    SearchLimits slice = limits;
    slice.playouts = 0;
    slice.stop_when_proven = !until_stopped;
    int done = 0;
    while (true) {
      slice.seconds = until_stopped
                          ? kSliceSeconds
                          : std::max(0.0, std::min(kSliceSeconds, limits.seconds > 0
                                                                      ? limits.seconds - elapsed()
                                                                      : kSliceSeconds));
      const SearchSummary s = mcts_.search(slice);
      done += s.playouts;
      if (!progress(s)) break;
      if (until_stopped) continue;
      if ((limits.seconds > 0 && elapsed() >= limits.seconds) ||
          (limits.playouts > 0 && done >= limits.playouts) || s.root_proven != 0)
        break;
    }
    last_ = mcts_.summary();
    last_.playouts = done;
    last_.seconds = elapsed();
    return last_;
  }

  // The last search's best move (kNoAction when it found none).
  Action best_action() const { return last_.best_action(); }
  // A move drawn by visit count at `temperature` (0: the most visited).
  Action choose(float temperature, Rng& rng) const { return mcts_.choose_action(temperature, rng); }

  const SearchSummary& last() const { return last_; }

  // Whether the last search says resign: its best move, searched at least
  // `min_visits` times and not a proven win, wins less than `below` (a win
  // rate in [0, 1]; 0: never).
  bool wants_resign(double below, int min_visits = 100) const {
    if (below <= 0 || last_.children.empty()) return false;
    const ChildInfo& best = last_.children.front();
    return best.visits >= min_visits && 0.5 * (best.q + 1.0) < below && best.proven <= 0;
  }

  // "N of M visits, win rate W%" (and a proof, when there is one): the last
  // search's best move for a board display. Empty before any search.
  std::string describe() const {
    if (last_.children.empty()) return {};
    const ChildInfo& best = last_.children.front();
    std::string s = std::to_string(best.visits) + " of " + std::to_string(last_.playouts) +
                    " visits, win rate " +
                    std::to_string(static_cast<int>(50.0f * (best.q + 1.0f))) + "%";
    if (best.proven > 0) s += ", a proven win";
    if (best.proven < 0) s += ", every move loses";
    return s;
  }

  // One line for a log: "N visits in S s (V visits/s); MOVE with n visits,
  // win rate W%; K nodes". Empty before any search.
  std::string report() const {
    if (last_.children.empty()) return {};
    const ChildInfo& best = last_.children.front();
    char line[256];
    std::snprintf(line, sizeof line,
                  "%d visits in %.2f s (%.0f visits/s); %s with %d visits, win rate %.1f%%; %u "
                  "nodes",
                  last_.playouts, last_.seconds, last_.playouts / std::max(last_.seconds, 1e-9),
                  mcts_.root_state().action_to_string(best.action).c_str(), best.visits,
                  50.0 * (best.q + 1.0), last_.nodes);
    return line;
  }

  const S& root_state() const { return mcts_.root_state(); }
  Mcts<S, E>& mcts() { return mcts_; }
  const Mcts<S, E>& mcts() const { return mcts_; }

 private:
  std::shared_ptr<const void> keep_alive_;  // declared before the tree: destroyed after it
  Mcts<S, E> mcts_;
  SearchSummary last_;
  bool synced_ = false;
};

}  // namespace arbor
