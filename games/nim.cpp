#include "games/nim.h"

#include <algorithm>
#include <charconv>

#include "core/check.h"
#include "games/zobrist.h"

namespace arbor::nim {

namespace {
constexpr std::uint64_t kSalt = 0x6e69'6d00;
constexpr std::uint64_t kSideKey = zobrist_key(kSalt, 1u << 16);
constexpr std::uint64_t pile_key(int pile, int count) {
  return zobrist_key(kSalt, static_cast<std::uint64_t>(pile * 64 + count));
}
}  // namespace

State::State(std::initializer_list<int> piles) {
  ARBOR_CHECK(piles.size() >= 1 && piles.size() <= static_cast<std::size_t>(kMaxPiles));
  for (int p : piles) {
    ARBOR_CHECK(p >= 0 && p <= kMaxPile);
    piles_[num_piles_++] = static_cast<std::int8_t>(p);
    stones_ += p;
    max_pile_ = std::max(max_pile_, p);
  }
  max_pile_ = std::max(max_pile_, 1);
  hash_ = compute_hash();
}

void State::legal_actions(ActionList& out) const {
  out.clear();
  for (int p = 0; p < num_piles_; ++p)
    for (int take = 1; take <= piles_[p]; ++take) out.push_back(p * max_pile_ + take - 1);
}

bool State::is_legal(Action a) const {
  if (a < 0 || a >= num_actions()) return false;
  return a % max_pile_ + 1 <= piles_[a / max_pile_];
}

void State::apply(Action a) {
  ARBOR_CHECK(is_legal(a));
  const int p = a / max_pile_;
  const int take = a % max_pile_ + 1;
  hash_ ^= pile_key(p, piles_[p]);
  piles_[p] = static_cast<std::int8_t>(piles_[p] - take);
  hash_ ^= pile_key(p, piles_[p]) ^ kSideKey;
  stones_ -= take;
  to_move_ = 1 - to_move_;
}

std::uint64_t State::compute_hash() const {
  std::uint64_t h = to_move_ == 1 ? kSideKey : 0;
  for (int p = 0; p < num_piles_; ++p) h ^= pile_key(p, piles_[p]);
  return h;
}

void State::encode(std::span<float> planes) const {
  ARBOR_CHECK_EQ(static_cast<int>(planes.size()), plane_shape().size());
  for (int p = 0; p < num_piles_; ++p)
    for (int j = 0; j < max_pile_; ++j) planes[p * max_pile_ + j] = piles_[p] > j ? 1.0f : 0.0f;
}

int State::nim_sum() const {
  int x = 0;
  for (int p = 0; p < num_piles_; ++p) x ^= piles_[p];
  return x;
}

std::string State::action_to_string(Action a) const {
  // "2:3" takes three stones from pile 2 (piles counted from 1).
  return std::to_string(a / max_pile_ + 1) + ":" + std::to_string(a % max_pile_ + 1);
}

std::optional<Action> State::parse_action(std::string_view text) const {
  const auto colon = text.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  int pile = 0, take = 0;
  auto r1 = std::from_chars(text.data(), text.data() + colon, pile);
  auto r2 = std::from_chars(text.data() + colon + 1, text.data() + text.size(), take);
  if (r1.ec != std::errc{} || r1.ptr != text.data() + colon || r2.ec != std::errc{} ||
      r2.ptr != text.data() + text.size())
    return std::nullopt;
  if (pile < 1 || pile > num_piles_ || take < 1 || take > max_pile_) return std::nullopt;
  return (pile - 1) * max_pile_ + take - 1;
}

std::string State::to_string() const {
  std::string s;
  for (int p = 0; p < num_piles_; ++p)
    s +=
        std::to_string(p + 1) + ": " + std::string(static_cast<std::size_t>(piles_[p]), '|') + "\n";
  return s;
}

}  // namespace arbor::nim
