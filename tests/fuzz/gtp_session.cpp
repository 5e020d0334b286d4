// A GTP session: the input's lines, one command each, into one engine, as a
// controller would send them. Beyond "no crash": every reply is one
// well-formed response (= or ?, the command's id echoed, text without an
// empty line, one blank line at the end), the engine answers every line
// after any error, and a rejected command leaves the position as it was.
#include <cctype>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "gtp/gtp_engine.h"
#include "tests/fuzz/check.h"

namespace {

using namespace arbor;

// Plays the first legal point that is not its own true eye: fast and
// deterministic, so the fuzzer's time goes to the protocol.
class FirstLegalPlayer final : public gtp::GoPlayer {
 public:
  go::Point genmove(const go::State& state, go::Color color, const gtp::ThinkLimits&, bool*,
                    const std::function<bool(const std::vector<gtp::MoveInfo>&)>*) override {
    const int n = state.size();
    for (int i = 0; i < n * n; ++i) {
      const go::Point p = state.board().point(i / n, i % n);
      if (state.is_legal_move(color, p) && !state.board().is_true_eye(p, color)) return p;
    }
    return go::kNoPoint;
  }
};

// The command's id and name as the engine reads them: control bytes but
// tabs dropped, '#' starts a comment, the first word all digits is an id.
struct Command {
  bool blank = true;
  std::string id, name;
};

Command read_command(std::string_view line) {
  std::string clean;
  for (const char ch : line) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '#') break;
    if (c == '\t')
      clean += ' ';
    else if (c >= 32 && c != 127)
      clean += ch;
  }
  std::vector<std::string> words;
  std::string word;
  for (const char ch : clean + " ") {
    if (ch == ' ') {
      if (!word.empty()) words.push_back(word);
      word.clear();
    } else {
      word += ch;
    }
  }
  Command c;
  if (words.empty()) return c;
  c.blank = false;
  std::size_t first = 0;
  bool digits = true;
  for (const char ch : words[0]) digits = digits && std::isdigit(static_cast<unsigned char>(ch));
  if (digits) {
    c.id = words[0];
    first = 1;
  }
  if (first < words.size()) c.name = words[first];
  return c;
}

// Files, long thinking and the end of the session are not the fuzzer's.
bool skipped(const std::string& name) {
  return name == "loadsgf" || name == "printsgf" || name == "quit" || name == "arbor-visits" ||
         name.find("analyze") != std::string::npos;
}

void check_reply(const std::string& reply, const Command& c, const std::string& line) {
  if (c.blank) {
    arbor::fuzz::require(reply.empty(), "a blank line got a reply: " + line);
    return;
  }
  arbor::fuzz::require(reply.size() >= 3 && (reply[0] == '=' || reply[0] == '?'),
                       "reply without = or ?: " + reply);
  arbor::fuzz::require(reply.compare(1, c.id.size(), c.id) == 0 &&
                           (reply.size() == 1 + c.id.size() + 2 || reply[1 + c.id.size()] == ' ' ||
                            reply[1 + c.id.size()] == '\n'),
                       "id '" + c.id + "' not echoed: " + reply);
  arbor::fuzz::require(reply.ends_with("\n\n"), "reply not ended by a blank line: " + reply);
  arbor::fuzz::require(reply.find("\n\n") == reply.size() - 2, "empty line inside: " + reply);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gtp::GtpConfig config;
  config.ownership_playouts = 8;  // final_score and friends, kept cheap
  gtp::GtpEngine engine(std::make_unique<FirstLegalPlayer>(), config);
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::size_t start = 0;
  for (int lines = 0; start < input.size() && lines < 400; ++lines) {
    std::size_t end = input.find('\n', start);
    if (end == std::string_view::npos) end = input.size();
    const std::string line(input.substr(start, end - start));
    start = end + 1;
    const Command c = read_command(line);
    if (skipped(c.name)) continue;
    const go::State before = engine.state();
    bool quit = false;
    const std::string reply = engine.handle_line(line, &quit);
    check_reply(reply, c, line);
    if (reply.starts_with("?"))
      arbor::fuzz::require(engine.state() == before,
                           "'" + line + "' was refused (" + reply + ") but changed the position");
  }
  return 0;
}
