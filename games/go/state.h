// Go as Arbor plays it: area scoring (Tromp-Taylor for a finished game),
// komi, positional superko, suicide illegal unless the rules allow it, pass
// always legal, the game over after two passes in a row, a resignation, or
// a move cap after which the position is scored.
//
// Players: 0 is Black, 1 is White. Actions: row * size + col for the points
// (row 0 at the top, GTP's highest row), size * size for pass.
//
// Handicap and komi: Arbor follows GTP and leaves komi as the controller
// sets it. Handicap stones are setup stones (White moves next); no
// compensation points are added to White's area, so a controller that wants
// the Chinese convention (White + one point per handicap stone) adds them to
// the komi it sends.
#pragma once

#include <bitset>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "games/game.h"
#include "games/go/board.h"
#include "games/go/move_features.h"

namespace arbor::go {

struct Rules {
  float komi = 7.0f;
  bool allow_suicide = false;  // Tromp-Taylor allows multi-stone suicide
  int max_plies = 0;           // 0: 3 * size * size
  bool operator==(const Rules&) const = default;
};
// 7.0 on 9x9 (and below), 7.5 above, as the engines users compare with do.
Rules default_rules(int size);

enum class Features : std::int8_t {
  kAlphaZero,  // 17 planes: 8 positions of own and opponent stones, colour to move
  kCompact,    // 14 planes: stones, empty, liberties 1/2/3+, ko, last two moves, edge, colour
  // 24 planes: kAlphaZero's 17, then the mover's stones in chains of exactly
  // 1, 2 and 3 liberties, the opponent's alike, and the point simple ko
  // forbids the mover. Liberties are what a small net reads worst from
  // stones alone (a long chain's count is a whole-board fact), and what
  // tactics turn on; the first 17 planes are kAlphaZero's, so a net of
  // those grows into this set with zero weights on the new planes.
  kAlphaZeroLiberties,
  // 26 planes: kAlphaZeroLiberties' 24, then the stones of every chain a
  // ladder kills (in atari with its owner to move, or with two liberties
  // and the opponent to move: games/go/ladder.h), and the mover's ataris
  // that start such a ladder. A ladder runs across the board, further than
  // a small net's convolutions see.
  kAlphaZeroLadders,
};
// Whether a net of set `narrow` grows into `wide`: wide's planes begin
// with narrow's (AlphaZero, then liberties, then ladders).
bool features_extend(Features wide, Features narrow);
int feature_planes(Features f);
// The set a net of `planes` input planes reads (every set's count differs).
std::optional<Features> features_for_planes(int planes);
// "alphazero", "compact", "alphazero-liberties"; and back (nullopt: unknown).
std::string_view feature_name(Features f);
std::optional<Features> features_named(std::string_view name);

struct Move {
  Point point;  // kNoPoint for pass
  Color color;
  bool operator==(const Move&) const = default;
};

class State : public PerfectInformation<State> {
 public:
  static constexpr std::string_view kName = "go";
  static constexpr int kHistory = 8;
  // Room for every move a game can hold: the cap is 3 * N * N plies, and
  // GTP may send a few past it.
  static constexpr int kMaxMoves = 4 * kMaxSize * kMaxSize;

  explicit State(int size = 9) : State(size, default_rules(size)) {}
  State(int size, const Rules& rules, Features features = Features::kAlphaZero);

  // --- the Game concept
  int to_move() const { return to_move_ == kBlack ? 0 : 1; }
  void legal_actions(ActionList& out) const;
  // The moves a tree search expands: the legal ones less those that fill a
  // single-point true eye of the mover's own (see fills_own_eye). A net never
  // meets such positions in self-play, and without this rule it fills its
  // own eyes in cleanup play after a disputed end until the group dies.
  void search_actions(ActionList& out) const;
  bool is_legal(Action a) const;
  void apply(Action a);
  bool is_terminal() const { return resigned_ != kEmpty || passes_ >= 2 || ply_ >= max_plies(); }
  Returns returns() const;
  std::uint64_t hash() const;
  std::uint64_t compute_hash() const;
  int num_actions() const { return size() * size() + 1; }
  PlaneShape plane_shape() const { return {feature_planes(features_), size(), size()}; }
  void encode(std::span<float> planes) const { encode_as(feature_planes(features_), planes); }
  // The Game concept's multi-feature encoding: a position encodes for a net
  // of any feature set (features_for_planes), whatever its own.
  bool encodes(int planes) const { return features_for_planes(planes).has_value(); }
  void encode_as(int planes, std::span<float> out) const;
  int num_symmetries() const { return 8; }
  Action symmetry_action(int sym, Action a) const;
  State transformed(int sym) const;
  std::string action_to_string(Action a) const;
  std::optional<Action> parse_action(std::string_view text) const;
  std::string to_string() const;
  static std::string player_name(int player) { return player == 0 ? "Black" : "White"; }
  // A random playout to the end on the fast board (the rollout evaluator
  // picks this up): eye-avoiding uniform moves, then the area score.
  Returns playout(Rng& rng) const;
  // The same with moves drawn from a softmax of score(move feature ids)
  // (games/go/move_features.h): AlphaGo's fast rollout policy.
  template <class Score>
  Returns playout_with(Rng& rng, Score&& score) const {
    if (is_terminal()) return returns();
    Board b = board_;
    const Point last = moves_.empty() ? kNoPoint : moves_[moves_.size() - 1].point;
    const int margin =
        policy_playout(b, to_move_, last, rng, std::max(0, max_plies() - ply_) + 2, score);
    const float s = static_cast<float>(margin) - rules_.komi;
    return s > 0 ? win_for(0) : s < 0 ? win_for(1) : kDraw;
  }

  // A move into a single-point true eye of the mover's own: never good,
  // so raw-policy games and rollouts skip it.
  bool fills_own_eye(Action a) const {
    const Point p = point_of(a);
    return p != kNoPoint && board_.is_true_eye(p, to_move_);
  }

  // --- Go
  int size() const { return board_.size(); }
  const Board& board() const { return board_; }
  const Rules& rules() const { return rules_; }
  void set_komi(float komi) { rules_.komi = komi; }
  Features features() const { return features_; }
  void set_features(Features f) { features_ = f; }
  Color color_to_move() const { return to_move_; }
  int ply() const { return ply_; }
  int passes() const { return passes_; }
  int max_plies() const;
  Action pass_action() const { return size() * size(); }
  Action action_of(Point p) const;  // kNoPoint -> pass
  Point point_of(Action a) const;   // pass -> kNoPoint

  // Moves by colour, as GTP's `play` sends them (either colour may move).
  bool is_legal_move(Color c, Point p) const;  // p == kNoPoint is a pass
  // Why a move is illegal, for error messages ("occupied", "suicide", "ko"...).
  std::string illegal_reason(Color c, Point p) const;
  void play(Color c, Point p);
  void set_to_move(Color c);
  void resign(Color loser);
  // Play goes on after two passes (dead-stone cleanup, GTP genmove after
  // the end): the pass count restarts.
  void resume() { passes_ = 0; }
  Color resigned() const { return resigned_; }
  bool history_full() const { return moves_.size() >= static_cast<std::size_t>(kMaxMoves); }

  // Setup stones (handicap, SGF AB/AW/AE), only before the first move.
  // Returns false (and changes nothing) when the result has a chain without
  // liberties or a move was already played.
  bool set_setup_stone(Point p, Color c);
  const FixedVector<Move, kMaxSize * kMaxSize>& setup() const { return setup_; }
  const FixedVector<Move, kMaxMoves>& moves() const { return moves_; }

  // Black's area minus White's, minus komi.
  float score() const { return static_cast<float>(board_.area_score()) - rules_.komi; }
  // The targets of a net's auxiliary heads, for a game over on the board
  // (two passes or the move cap; not a resignation): every point's final
  // owner by area, in plane order, +1 `player`'s, -1 the other's, 0
  // neither; and the margin, `player`'s area minus the other's with komi
  // counted, over the board's area. False, and nothing written, otherwise.
  bool final_ownership(int player, std::span<float> owner, float& margin) const;

  bool operator==(const State& other) const;

 private:
  bool superko_violation(Color c, Point p) const;
  void remember_position();
  void record_board();

  Board board_;
  Rules rules_;
  Features features_;
  Color to_move_ = kBlack;
  Color resigned_ = kEmpty;
  int ply_ = 0;
  int passes_ = 0;
  FixedVector<Move, kMaxSize * kMaxSize> setup_;
  FixedVector<Move, kMaxMoves> moves_;
  // Every position so far (stones only) for positional superko, with a
  // Bloom filter in front so most legality checks never scan the list.
  FixedVector<std::uint64_t, kMaxMoves + 1> positions_;
  std::bitset<4096> position_filter_;
  // The last kHistory boards (this one first) for the AlphaZero features.
  std::array<std::array<std::int8_t, kMaxSize * kMaxSize>, kHistory> past_{};
};

// GTP fixed handicap placement (the reference implementation's order), or
// nothing when the size and count have none (count 2..9; at most 4 on 7x7
// and even sizes; none below 7x7).
std::optional<std::vector<Point>> fixed_handicap(const Board& board, int count);

}  // namespace arbor::go
