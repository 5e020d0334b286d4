// A deliberately naive Go: a plain grid, flood fills for every chain and
// liberty question, and the whole board history as strings for positional
// superko. Slow and obviously right; the differential test holds the fast
// board to it.
#pragma once

#include <string>
#include <unordered_set>
#include <vector>

namespace arbor::testing {

class NaiveGo {
 public:
  // Colours: '.' empty, 'X' black, 'O' white.
  explicit NaiveGo(int size, bool allow_suicide = false) : n_(size), suicide_(allow_suicide) {
    grid_.assign(static_cast<std::size_t>(n_ * n_), '.');
    history_.insert(grid_);
  }

  int size() const { return n_; }
  char at(int r, int c) const { return grid_[static_cast<std::size_t>(r * n_ + c)]; }
  int captured_by(char color) const { return color == 'X' ? black_captures_ : white_captures_; }

  // The board after `color` plays (r, c), or "" when that is illegal.
  std::string result_of(int r, int c, char color) const {
    if (at(r, c) != '.') return "";
    std::string g = grid_;
    g[static_cast<std::size_t>(r * n_ + c)] = color;
    const char other = color == 'X' ? 'O' : 'X';
    for (auto [nr, nc] : neighbors(r, c))
      if (g[idx(nr, nc)] == other && liberties(g, nr, nc) == 0) remove_chain(g, nr, nc);
    if (liberties(g, r, c) == 0) {
      if (!suicide_) return "";
      remove_chain(g, r, c);
    }
    if (history_.contains(g)) return "";
    return g;
  }

  bool is_legal(int r, int c, char color) const { return !result_of(r, c, color).empty(); }

  void play(int r, int c, char color) {
    std::string g = result_of(r, c, color);
    int removed_other = 0, removed_own = 0;
    const char other = color == 'X' ? 'O' : 'X';
    for (std::size_t i = 0; i < g.size(); ++i) {
      removed_other += grid_[i] == other && g[i] == '.';
      removed_own += grid_[i] == color && g[i] == '.';
    }
    removed_own += g[idx(r, c)] == '.';  // a suicide takes the played stone too
    (color == 'X' ? black_captures_ : white_captures_) += removed_other;
    (color == 'X' ? white_captures_ : black_captures_) += removed_own;
    grid_ = g;
    history_.insert(grid_);
  }

  // Tromp-Taylor: stones, plus empty regions that reach only one colour.
  int area_score() const {
    int score = 0;
    std::vector<bool> seen(grid_.size(), false);
    for (int r = 0; r < n_; ++r)
      for (int c = 0; c < n_; ++c) {
        const char ch = at(r, c);
        if (ch != '.') {
          score += ch == 'X' ? 1 : -1;
          continue;
        }
        if (seen[idx(r, c)]) continue;
        std::vector<std::pair<int, int>> region, stack{{r, c}};
        seen[idx(r, c)] = true;
        bool black = false, white = false;
        while (!stack.empty()) {
          auto [cr, cc] = stack.back();
          stack.pop_back();
          region.push_back({cr, cc});
          for (auto [nr, nc] : neighbors(cr, cc)) {
            const char nch = at(nr, nc);
            black = black || nch == 'X';
            white = white || nch == 'O';
            if (nch == '.' && !seen[idx(nr, nc)]) {
              seen[idx(nr, nc)] = true;
              stack.push_back({nr, nc});
            }
          }
        }
        if (black != white) score += (black ? 1 : -1) * static_cast<int>(region.size());
      }
    return score;
  }

  const std::string& grid() const { return grid_; }

 private:
  std::size_t idx(int r, int c) const { return static_cast<std::size_t>(r * n_ + c); }

  std::vector<std::pair<int, int>> neighbors(int r, int c) const {
    std::vector<std::pair<int, int>> out;
    if (r > 0) out.push_back({r - 1, c});
    if (r + 1 < n_) out.push_back({r + 1, c});
    if (c > 0) out.push_back({r, c - 1});
    if (c + 1 < n_) out.push_back({r, c + 1});
    return out;
  }

  std::vector<std::pair<int, int>> chain(const std::string& g, int r, int c) const {
    const char color = g[idx(r, c)];
    std::vector<bool> seen(g.size(), false);
    std::vector<std::pair<int, int>> out, stack{{r, c}};
    seen[idx(r, c)] = true;
    while (!stack.empty()) {
      auto [cr, cc] = stack.back();
      stack.pop_back();
      out.push_back({cr, cc});
      for (auto [nr, nc] : neighbors(cr, cc))
        if (g[idx(nr, nc)] == color && !seen[idx(nr, nc)]) {
          seen[idx(nr, nc)] = true;
          stack.push_back({nr, nc});
        }
    }
    return out;
  }

  int liberties(const std::string& g, int r, int c) const {
    std::vector<bool> seen(g.size(), false);
    int libs = 0;
    for (auto [cr, cc] : chain(g, r, c))
      for (auto [nr, nc] : neighbors(cr, cc))
        if (g[idx(nr, nc)] == '.' && !seen[idx(nr, nc)]) {
          seen[idx(nr, nc)] = true;
          ++libs;
        }
    return libs;
  }

  void remove_chain(std::string& g, int r, int c) const {
    for (auto [cr, cc] : chain(g, r, c)) g[idx(cr, cc)] = '.';
  }

  int n_;
  bool suicide_;
  std::string grid_;
  std::unordered_set<std::string> history_;
  int black_captures_ = 0, white_captures_ = 0;
};

}  // namespace arbor::testing
