#include "gtp/sgf.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

namespace arbor::sgf {

namespace {

constexpr std::size_t kMaxDepth = 10000;

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

std::string printable(char c) {
  if (std::isprint(static_cast<unsigned char>(c))) return std::string("'") + c + "'";
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", static_cast<unsigned char>(c));
  return buf;
}

class Parser {
 public:
  explicit Parser(std::string_view text) : t_(text) {}

  std::vector<Node> collection() {
    std::vector<Node> trees;
    skip_space();
    if (pos_ >= t_.size()) throw SgfError(0, "no game tree: the input is empty");
    while (true) {
      skip_space();
      if (pos_ >= t_.size()) break;
      if (t_[pos_] != '(')
        throw SgfError(pos_, "expected '(' to start a game tree, found " + printable(t_[pos_]));
      trees.push_back(tree());
    }
    return trees;
  }

 private:
  struct Frame {
    Node* current;  // the node new nodes of this tree hang from
    std::size_t open;
    bool has_node;
  };

  // GameTree = "(" Node+ GameTree* ")", read without recursion so that deep
  // nesting cannot exhaust the stack.
  Node tree() {
    Node holder;
    std::vector<Frame> stack{{&holder, pos_, false}};
    ++pos_;
    while (true) {
      skip_space();
      if (pos_ >= t_.size())
        throw SgfError(stack.back().open, "the game tree opened here is never closed (input ends)");
      Frame& f = stack.back();
      const char c = t_[pos_];
      if (c == ';') {
        f.current->children.push_back(node());
        f.current = &f.current->children.back();
        f.has_node = true;
      } else if (c == '(') {
        if (!f.has_node) throw SgfError(pos_, "a game tree must start with a node (';')");
        if (stack.size() >= kMaxDepth) throw SgfError(pos_, "variations nested too deeply");
        stack.push_back({f.current, pos_, false});
        ++pos_;
      } else if (c == ')') {
        if (!f.has_node) throw SgfError(pos_, "empty game tree");
        stack.pop_back();
        ++pos_;
        if (stack.empty()) return std::move(holder.children.front());
      } else {
        throw SgfError(pos_, "unexpected " + printable(c) + " between nodes");
      }
    }
  }

  Node node() {
    Node n;
    n.offset = pos_;
    ++pos_;  // ';'
    while (true) {
      skip_space();
      if (pos_ >= t_.size()) return n;
      const char c = t_[pos_];
      if (!std::isalpha(static_cast<unsigned char>(c))) return n;
      const std::size_t id_at = pos_;
      Property p;
      while (pos_ < t_.size() && std::isalpha(static_cast<unsigned char>(t_[pos_]))) {
        // FF[3] allowed lower-case letters inside identifiers; they carry no meaning.
        if (std::isupper(static_cast<unsigned char>(t_[pos_]))) p.id += t_[pos_];
        ++pos_;
      }
      if (p.id.empty()) throw SgfError(id_at, "property identifier without capital letters");
      skip_space();
      if (pos_ >= t_.size() || t_[pos_] != '[')
        throw SgfError(pos_, "property " + p.id + " has no value");
      while (pos_ < t_.size() && t_[pos_] == '[') {
        p.value_offsets.push_back(pos_);
        p.values.push_back(value());
        skip_space();
      }
      // A repeated identifier in one node adds its values to the first.
      bool merged = false;
      for (Property& q : n.properties)
        if (q.id == p.id) {
          q.values.insert(q.values.end(), p.values.begin(), p.values.end());
          q.value_offsets.insert(q.value_offsets.end(), p.value_offsets.begin(),
                                 p.value_offsets.end());
          merged = true;
        }
      if (!merged) n.properties.push_back(std::move(p));
    }
  }

  std::string value() {
    const std::size_t open = pos_++;
    std::string v;
    while (true) {
      if (pos_ >= t_.size())
        throw SgfError(open, "the value opened here is never closed ('[' without ']')");
      const char c = t_[pos_++];
      if (c == ']') return v;
      if (c == '\\') {
        if (pos_ >= t_.size())
          throw SgfError(open, "the value opened here is never closed (input ends after '\\')");
        const char e = t_[pos_++];
        if (e == '\n' || e == '\r') {  // soft line break
          if (pos_ < t_.size() && (t_[pos_] == '\n' || t_[pos_] == '\r') && t_[pos_] != e) ++pos_;
          continue;
        }
        v += e;
        continue;
      }
      v += c;
    }
  }

  void skip_space() {
    while (pos_ < t_.size() && is_space(t_[pos_])) ++pos_;
  }

  std::string_view t_;
  std::size_t pos_ = 0;
};

int parse_int(const std::string& s, std::size_t offset, const char* what) {
  int v = 0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  while (b < e && is_space(*b)) ++b;
  while (e > b && is_space(e[-1])) --e;
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec != std::errc{} || ptr != e)
    throw SgfError(offset, std::string("bad ") + what + " '" + s + "'");
  return v;
}

float parse_float(const std::string& s, std::size_t offset, const char* what) {
  double v = 0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  while (b < e && is_space(*b)) ++b;
  while (e > b && is_space(e[-1])) --e;
  if (b < e && *b == '+') ++b;  // from_chars takes no plus sign
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec != std::errc{} || ptr != e || !std::isfinite(v) || std::fabs(v) > 1e4)
    throw SgfError(offset, std::string("bad ") + what + " '" + s + "'");
  return static_cast<float>(v);
}

go::Point parse_point(const go::Board& b, const std::string& v, std::size_t offset) {
  const int n = b.size();
  if (v.size() != 2) throw SgfError(offset, "bad point '" + v + "'");
  const int col = v[0] - 'a', row = v[1] - 'a';
  if (col < 0 || col >= n || row < 0 || row >= n)
    throw SgfError(offset, "point '" + v + "' is off the board");
  return b.point(row, col);
}

// AB/AW/AE values: single points or FF[4] rectangles "aa:cc".
void parse_point_list(const go::Board& b, const Property& p, go::Color color,
                      std::vector<go::Move>& out, std::vector<std::size_t>& offsets) {
  for (std::size_t i = 0; i < p.values.size(); ++i) {
    const std::string& v = p.values[i];
    const std::size_t at = p.value_offsets[i];
    const auto colon = v.find(':');
    if (colon == std::string::npos) {
      out.push_back({parse_point(b, v, at), color});
      offsets.push_back(at);
      continue;
    }
    const go::Point a = parse_point(b, v.substr(0, colon), at);
    const go::Point z = parse_point(b, v.substr(colon + 1), at);
    const int r0 = std::min(b.row(a), b.row(z)), r1 = std::max(b.row(a), b.row(z));
    const int c0 = std::min(b.col(a), b.col(z)), c1 = std::max(b.col(a), b.col(z));
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        out.push_back({b.point(r, c), color});
        offsets.push_back(at);
      }
  }
}

std::string point_text(const go::Board& b, go::Point p) {
  if (p == go::kNoPoint) return "";
  return {static_cast<char>('a' + b.col(p)), static_cast<char>('a' + b.row(p))};
}

std::string number_text(float x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

}  // namespace

const Property* Node::find(std::string_view id) const {
  for (const Property& p : properties)
    if (p.id == id) return &p;
  return nullptr;
}

std::vector<Node> parse(std::string_view text) { return Parser(text).collection(); }

std::string escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == ']' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

GoRecord read_go(std::string_view text) {
  const std::vector<Node> trees = parse(text);
  const Node& root = trees.front();
  GoRecord r;
  if (const Property* gm = root.find("GM")) {
    if (gm->values.front() != "1")
      throw SgfError(gm->value_offsets.front(), "not a Go game (GM[" + gm->values.front() + "])");
  }
  if (const Property* sz = root.find("SZ")) {
    const std::string& v = sz->values.front();
    const auto colon = v.find(':');
    if (colon != std::string::npos) {
      const int w = parse_int(v.substr(0, colon), sz->value_offsets.front(), "board size");
      const int h = parse_int(v.substr(colon + 1), sz->value_offsets.front(), "board size");
      if (w != h)
        throw SgfError(sz->value_offsets.front(),
                       "rectangular boards (SZ[" + v + "]) are not supported");
      r.size = w;
    } else {
      r.size = parse_int(v, sz->value_offsets.front(), "board size");
    }
    if (r.size < go::kMinSize || r.size > go::kMaxSize)
      throw SgfError(sz->value_offsets.front(),
                     "unsupported board size " + v + " (Arbor plays 2..19)");
  }
  if (const Property* km = root.find("KM")) {
    r.komi = parse_float(km->values.front(), km->value_offsets.front(), "komi");
    r.komi_given = true;
  }
  if (const Property* ha = root.find("HA"))
    r.handicap = parse_int(ha->values.front(), ha->value_offsets.front(), "handicap");
  auto text_of = [&](const char* id) {
    const Property* p = root.find(id);
    return p ? p->values.front() : std::string{};
  };
  r.rules = text_of("RU");
  r.black = text_of("PB");
  r.white = text_of("PW");
  r.result = text_of("RE");
  r.date = text_of("DT");

  const go::Board board(r.size);
  std::vector<std::size_t> setup_offsets;
  const Node* node = &root;
  r.comments.push_back(text_of("C"));
  while (node != nullptr) {
    const Property* b = node->find("B");
    const Property* w = node->find("W");
    for (const auto& [id, color] :
         {std::pair{"AB", go::kBlack}, {"AW", go::kWhite}, {"AE", go::kEmpty}}) {
      const Property* p = node->find(id);
      if (p == nullptr) continue;
      if (!r.moves.empty())
        throw SgfError(p->value_offsets.front(),
                       "setup stones after the first move are not supported");
      parse_point_list(board, *p, color, r.setup, setup_offsets);
    }
    if (const Property* pl = node->find("PL")) {
      const std::string& v = pl->values.front();
      if (v != "B" && v != "W" && v != "b" && v != "w")
        throw SgfError(pl->value_offsets.front(), "bad player '" + v + "'");
      if (r.moves.empty()) r.to_move = (v == "B" || v == "b") ? go::kBlack : go::kWhite;
    }
    if (b != nullptr && w != nullptr)
      throw SgfError(node->offset, "a node with both a black and a white move");
    if (const Property* m = b ? b : w) {
      const std::string& v = m->values.front();
      const bool pass = v.empty() || (v == "tt" && r.size <= 19);
      r.moves.push_back({pass ? go::kNoPoint : parse_point(board, v, m->value_offsets.front()),
                         b ? go::kBlack : go::kWhite});
      r.move_offsets.push_back(m->value_offsets.front());
      const Property* c = node->find("C");
      r.comments.push_back(c ? c->values.front() : std::string{});
    }
    node = node->children.empty() ? nullptr : &node->children.front();
  }
  // The setup is the placement it leaves: a point set twice (AE after AB, a
  // later node's AB over the root's) counts once, by its last value, a point
  // left empty is no setup, and Black's stones come before White's, as
  // write_go groups them, so that a record reads back the same.
  std::vector<go::Move> placed;
  std::vector<std::size_t> placed_offsets;
  for (std::size_t i = 0; i < r.setup.size(); ++i) {
    std::size_t j = 0;
    while (j < placed.size() && placed[j].point != r.setup[i].point) ++j;
    if (j == placed.size()) {
      placed.push_back(r.setup[i]);
      placed_offsets.push_back(setup_offsets[i]);
    } else {
      placed[j].color = r.setup[i].color;
      placed_offsets[j] = setup_offsets[i];
    }
  }
  r.setup.clear();
  setup_offsets.clear();
  for (const go::Color colour : {go::kBlack, go::kWhite})
    for (std::size_t j = 0; j < placed.size(); ++j)
      if (placed[j].color == colour) {
        r.setup.push_back(placed[j]);
        setup_offsets.push_back(placed_offsets[j]);
      }
  // An illegal setup is reported here, where the offending value is known.
  go::State probe(r.size);
  for (std::size_t i = 0; i < r.setup.size(); ++i)
    if (!probe.set_setup_stone(r.setup[i].point, r.setup[i].color))
      throw SgfError(setup_offsets[i], "setup leaves a chain without liberties");
  if (r.handicap < 0 || r.handicap > r.size * r.size)
    throw SgfError(root.offset, "bad handicap " + std::to_string(r.handicap));
  return r;
}

go::State replay(const GoRecord& record) {
  go::Rules rules = go::default_rules(record.size);
  if (record.komi_given) rules.komi = record.komi;
  go::State s(record.size, rules);
  for (const go::Move& m : record.setup)
    if (!s.set_setup_stone(m.point, m.color))
      throw SgfError(0, "setup leaves a chain without liberties");
  bool black_setup = false;
  for (const go::Move& m : record.setup) black_setup = black_setup || m.color == go::kBlack;
  if (record.to_move != go::kEmpty) {
    s.set_to_move(record.to_move);
  } else if (!record.moves.empty()) {
    s.set_to_move(record.moves.front().color);
  } else if (black_setup && record.handicap > 0) {
    s.set_to_move(go::kWhite);
  }
  for (std::size_t i = 0; i < record.moves.size(); ++i) {
    const go::Move& m = record.moves[i];
    const std::size_t at = i < record.move_offsets.size() ? record.move_offsets[i] : 0;
    if (s.history_full()) throw SgfError(at, "too many moves");
    if (!s.is_legal_move(m.color, m.point)) {
      const std::string name = s.action_to_string(s.action_of(m.point));
      throw SgfError(at, std::string("illegal move ") + (m.color == go::kBlack ? "B " : "W ") +
                             name + " (" + s.illegal_reason(m.color, m.point) + ")");
    }
    s.play(m.color, m.point);
  }
  return s;
}

std::string write_go(const GoRecord& r) {
  const go::Board board(r.size);
  std::string out = "(;GM[1]FF[4]CA[UTF-8]AP[Arbor]SZ[" + std::to_string(r.size) + "]";
  if (r.komi_given) out += "KM[" + number_text(r.komi) + "]";
  auto text = [&](const char* id, const std::string& v) {
    if (!v.empty()) out += std::string(id) + "[" + escape(v) + "]";
  };
  text("RU", r.rules);
  text("PB", r.black);
  text("PW", r.white);
  text("RE", r.result);
  text("DT", r.date);
  if (r.handicap > 0) out += "HA[" + std::to_string(r.handicap) + "]";
  if (!r.comments.empty()) text("C", r.comments.front());
  for (const auto& [id, color] :
       {std::pair{"AB", go::kBlack}, {"AW", go::kWhite}, {"AE", go::kEmpty}}) {
    std::string values;
    for (const go::Move& m : r.setup)
      if (m.color == color) {
        values += '[';
        values += point_text(board, m.point);
        values += ']';
      }
    if (!values.empty()) out += id + values;
  }
  if (r.to_move != go::kEmpty) out += r.to_move == go::kBlack ? "PL[B]" : "PL[W]";
  for (std::size_t i = 0; i < r.moves.size(); ++i) {
    out += "\n;";
    out += r.moves[i].color == go::kBlack ? "B[" : "W[";
    out += point_text(board, r.moves[i].point) + "]";
    if (i + 1 < r.comments.size() && !r.comments[i + 1].empty()) text("C", r.comments[i + 1]);
  }
  out += ")\n";
  return out;
}

GoRecord record_of(const go::State& state, const std::string& black, const std::string& white,
                   const std::string& result) {
  GoRecord r;
  r.size = state.size();
  r.komi = state.rules().komi;
  r.komi_given = true;
  r.rules = "Chinese";  // area scoring with positional superko is the nearest named ruleset
  r.black = black;
  r.white = white;
  r.result = result;
  r.setup.assign(state.setup().begin(), state.setup().end());
  int black_stones = 0, white_stones = 0;
  for (const go::Move& m : r.setup) (m.color == go::kBlack ? black_stones : white_stones) += 1;
  if (white_stones == 0 && black_stones >= 2) r.handicap = black_stones;
  r.moves.assign(state.moves().begin(), state.moves().end());
  if (r.moves.empty() || (!r.setup.empty() && r.moves.front().color != go::kBlack))
    r.to_move = r.moves.empty() ? state.color_to_move() : r.moves.front().color;
  r.comments.assign(r.moves.size() + 1, std::string{});
  return r;
}

}  // namespace arbor::sgf
