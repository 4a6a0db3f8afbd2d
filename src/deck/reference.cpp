#include "deck/reference.hpp"

#include <algorithm>

namespace meltdem::io {

namespace {
struct Line {
  std::string_view text;
  std::size_t begin;  // offset in the manual
};

std::vector<Line> lines(std::string_view m) {
  std::vector<Line> out;
  std::size_t at = 0;
  while (at < m.size()) {
    const std::size_t nl = m.find('\n', at);
    const std::size_t end = nl == std::string_view::npos ? m.size() : nl;
    out.push_back({m.substr(at, end - at), at});
    at = end + 1;
  }
  return out;
}

// The heading level of a line (0: not a heading). Lines inside code fences are skipped by the caller.
int level(std::string_view l) {
  int n = 0;
  while (n < static_cast<int>(l.size()) && l[static_cast<std::size_t>(n)] == '#') ++n;
  return n > 0 && n < static_cast<int>(l.size()) && l[static_cast<std::size_t>(n)] == ' ' ? n : 0;
}

// The words a level-3 heading names: the first word of each backticked span.
std::vector<std::string> named(std::string_view heading) {
  std::vector<std::string> w;
  std::size_t at = 0;
  for (;;) {
    const std::size_t open = heading.find('`', at);
    if (open == std::string_view::npos) break;
    const std::size_t close = heading.find('`', open + 1);
    if (close == std::string_view::npos) break;
    const std::string_view span = heading.substr(open + 1, close - open - 1);
    const std::string_view first = span.substr(0, span.find(' '));
    // Only command words: "`${NAME}` and `--var`" name syntax, not commands.
    if (!first.empty() && std::all_of(first.begin(), first.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == '_'; }))
      w.emplace_back(first);
    at = close + 1;
  }
  return w;
}

template <class F>
void eachHeading(std::string_view manual, F&& f) {
  bool fence = false;
  const std::vector<Line> ls = lines(manual);
  for (std::size_t k = 0; k < ls.size(); ++k) {
    if (ls[k].text.starts_with("```")) fence = !fence;
    if (fence) continue;
    if (const int lv = level(ls[k].text)) f(ls, k, lv);
  }
}
}  // namespace

std::vector<std::string> referenceWords(std::string_view manual) {
  std::vector<std::string> out;
  eachHeading(manual, [&](const std::vector<Line>& ls, std::size_t k, int lv) {
    if (lv != 3) return;
    for (std::string& w : named(ls[k].text))
      if (std::find(out.begin(), out.end(), w) == out.end()) out.push_back(std::move(w));
  });
  return out;
}

std::optional<std::string> referenceSection(std::string_view manual, std::string_view word) {
  std::optional<std::size_t> begin;
  std::size_t end = manual.size();
  eachHeading(manual, [&](const std::vector<Line>& ls, std::size_t k, int lv) {
    if (begin) {
      if (lv <= 3 && end == manual.size()) end = ls[k].begin;
      return;
    }
    if (lv != 3) return;
    for (const std::string& w : named(ls[k].text))
      if (w == word) begin = ls[k].begin;
  });
  if (!begin) return std::nullopt;
  std::string s(manual.substr(*begin, end - *begin));
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s + "\n";
}

}  // namespace meltdem::io
