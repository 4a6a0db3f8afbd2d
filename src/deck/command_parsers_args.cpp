#include "deck/command_parsers_args.hpp"

#include <cmath>

#include "config/physical_limits.hpp"
#include "deck/expr.hpp"
#include "deck/lexer_numbers.hpp"
#include "deck/suggest.hpp"

namespace meltdem::io {

Range anyNumber() { return Range{}; }
Range positive() { return Range{0, Range{}.hi, true, false, "> 0", {}}; }
Range nonNegative() { return Range{0, Range{}.hi, false, false, ">= 0", {}}; }
Range openClosed(double lo, double hi) {
  return Range{lo, hi, true, false, "in (" + formatNumber(lo) + ", " + formatNumber(hi) + "]", {}};
}
Range openOpen(double lo, double hi) {
  return Range{lo, hi, true, true, "in (" + formatNumber(lo) + ", " + formatNumber(hi) + ")", {}};
}

namespace {
constexpr const char* kPhysicalWhy =
    "the physical range of this quantity (far beyond any real run, and small enough that masses and energies stay finite "
    "in double arithmetic): check the value and its unit (SI)";
Range symmetric(double bound, const char* unit) {
  return Range{-bound, bound, false, false, "in [-" + formatNumber(bound) + ", " + formatNumber(bound) + "] " + unit, kPhysicalWhy};
}
Range upTo(double bound, const char* unit) {
  return Range{0, bound, true, false, "in (0, " + formatNumber(bound) + "] " + unit, kPhysicalWhy};
}
Range fromZero(double bound, const char* unit) {
  return Range{0, bound, false, false, "in [0, " + formatNumber(bound) + "] " + unit, kPhysicalWhy};
}
}  // namespace

Range lengthRange() { return symmetric(limits::kMaxLength, "m"); }
Range positiveLength() { return upTo(limits::kMaxLength, "m"); }
Range densityRange() { return upTo(limits::kMaxDensity, "kg/m^3"); }
Range modulusRange() { return upTo(limits::kMaxModulus, "Pa"); }
Range speedRange() { return symmetric(limits::kMaxSpeed, "m/s (the speed of light)"); }
Range angularSpeedRange() { return symmetric(limits::kMaxAngularSpeed, "rad/s"); }
Range massRange() { return fromZero(limits::kMaxMass, "kg"); }
Range temperatureRange() { return upTo(limits::kMaxTemperature, "K"); }
Range temperatureOrZero() { return fromZero(limits::kMaxTemperature, "K"); }
Range speedBound() { return upTo(limits::kMaxSpeed, "m/s (the speed of light)"); }
Range conductivityRange() { return upTo(limits::kMaxConductivity, "W/(m K)"); }
Range htcRange() { return fromZero(limits::kMaxHeatTransferCoefficient, "W/(m^2 K)"); }
Range specificHeatRange() { return upTo(limits::kMaxSpecificHeat, "J/(kg K)"); }
Range heatCapacityRange() { return upTo(limits::kMaxHeatCapacity, "J/K"); }
Range latentHeatRange() { return upTo(limits::kMaxLatentHeat, "J/kg"); }
Range powerRange() { return symmetric(limits::kMaxPower, "W"); }
Range viscosityRange() { return upTo(limits::kMaxViscosity, "Pa s"); }
Range positiveMass(const char* unit) { return upTo(limits::kMaxMass, unit); }
Range areaRange() { return upTo(limits::kMaxLength * limits::kMaxLength, "m^2"); }
Range volumeRange() { return upTo(limits::kMaxLength * limits::kMaxLength * limits::kMaxLength, "m^3"); }

namespace {

std::string describe(const Token& t) {
  switch (t.kind) {
    case TokKind::Vector: return "the vector " + shown(t.text);
    case TokKind::List: return "the list " + shown(t.text);
    default: return shown(t.text);
  }
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

// A keyword whose value is a name (an id, a material, a file): any word is a valid name
// there, keywords included ('region id low ...').
bool takesAName(const KeySpec& k) {
  const std::string_view e = k.expects;
  auto ends = [&](std::string_view tail) { return e.size() >= tail.size() && e.substr(e.size() - tail.size()) == tail; };
  return k.arity == 1 && (ends("name") || ends(" id"));
}

}  // namespace

Args::Args(ParseContext& ctx, const CommandLine& cl, int positional, std::vector<KeySpec> keys,
           std::vector<std::string_view> positionalLabels)
    : ctx_(ctx), cl_(cl), keys_(std::move(keys)) {
  const auto& toks = cl_.tokens;
  const std::size_t n = toks.size();
  auto isKey = [&](std::size_t i) { return toks[i].kind == TokKind::Word && spec(toks[i].text); };
  std::size_t i = 1;
  for (int p = 0; p < positional; ++p) {
    if (i < n && !isKey(i)) {
      positional_.push_back(i++);
      continue;
    }
    positional_.push_back(std::nullopt);
    const std::string label = p < static_cast<int>(positionalLabels.size())
                                  ? std::string(positionalLabels[p])
                                  : "value";
    ctx_.error(i < n ? at(toks[i]) : cmdLoc(),
               "missing " + label + " after " + quoted(command()),
               i < n ? "found the keyword " + shown(toks[i].text) + " instead" : std::string());
  }
  std::vector<std::string> keyNames;
  for (const auto& k : keys_) keyNames.emplace_back(k.name);
  while (i < n) {
    const Token& t = toks[i];
    const KeySpec* s = t.kind == TokKind::Word ? spec(t.text) : nullptr;
    if (!s) {
      // A value after a flag keyword (e.g. 'ranz_marshall yes'): the flag takes none.
      if (i > 1 && toks[i - 1].kind == TokKind::Word) {
        const KeySpec* prev = spec(toks[i - 1].text);
        if (prev && prev->arity == 0) {
          ctx_.error(at(t), quoted(prev->name) + " takes no value, got " + describe(t),
                     "it is a flag: write '" + std::string(prev->name) + "' alone");
          ++i;
          continue;
        }
      }
      const bool looksLikeValue =
          t.kind != TokKind::Word || parseDecimal(t.text).status != NumStatus::NotANumber;
      if (keys_.empty()) {
        ctx_.error(at(t), "unexpected " + describe(t) + " after " + quoted(command()),
                   quoted(command()) + " takes " + std::to_string(positional) +
                       (positional == 1 ? " value" : " values") + " and no keywords");
        break;  // one complaint about the tail is enough
      } else if (looksLikeValue) {
        ctx_.error(at(t), "unexpected value " + describe(t) + " in " + quoted(command()),
                   "expected a keyword (" + joinNames(keyNames) + ")");
      } else {
        const auto near = ctx_.diags.muted() ? std::nullopt : closestMatch(t.text, keyNames);
        // A misspelt required keyword is reported here, not again as "missing".
        if (near) typoFor_.push_back(*near);
        ctx_.error(at(t), "unknown keyword " + shown(t.text) + " for " + quoted(command()),
                   near ? "did you mean '" + *near + "'?"
                        : "valid keywords of " + command() + ": " + joinNames(keyNames));
        ++i;
        if (i < n && !isKey(i)) ++i;  // its presumed value: one error per bad word
        continue;
      }
      ++i;
      continue;
    }
    Entry e{s->name, i, {}};
    ++i;
    const std::size_t want = s->arity < 0 ? n : static_cast<std::size_t>(s->arity);
    if (takesAName(*s) && i < n && toks[i].kind == TokKind::Word) e.vals.push_back(i++);
    while (e.vals.size() < want && i < n && !isKey(i)) e.vals.push_back(i++);
    e.valueMissing = s->arity != 0 && (e.vals.empty() || (s->arity > 0 && e.vals.size() < want));
    if (const Entry* first = find(s->name)) {
      ctx_.error(at(t), "keyword " + shown(t.text) + " given twice in " + quoted(command()),
                 "first given at " + at(toks[first->keyTok]).str());
      continue;
    }
    if (e.valueMissing) {
      std::string hint = s->expects.empty() ? std::string() : "expected " + std::string(s->expects);
      if (i < n) hint += (hint.empty() ? "" : "; ") + std::string("found the keyword ") + shown(toks[i].text);
      ctx_.error(at(t), "missing value for keyword " + shown(t.text), hint);
    }
    entries_.push_back(std::move(e));
  }
}

const KeySpec* Args::spec(std::string_view word) const {
  for (const auto& k : keys_)
    if (k.name == word) return &k;
  return nullptr;
}

const Args::Entry* Args::find(std::string_view key) const {
  for (const auto& e : entries_)
    if (e.name == key) return &e;
  return nullptr;
}

const Token* Args::pos(int i) const {
  if (i < 0 || i >= static_cast<int>(positional_.size()) || !positional_[i]) return nullptr;
  return &cl_.tokens[*positional_[i]];
}

const Token* Args::keyToken(std::string_view key) const {
  const Entry* e = find(key);
  return e ? &cl_.tokens[e->keyTok] : nullptr;
}

const Token* Args::value(std::string_view key) const {
  const Entry* e = find(key);
  return (e && !e->valueMissing && !e->vals.empty()) ? &cl_.tokens[e->vals[0]] : nullptr;
}

std::vector<const Token*> Args::values(std::string_view key) const {
  std::vector<const Token*> v;
  if (const Entry* e = find(key))
    for (std::size_t i : e->vals) v.push_back(&cl_.tokens[i]);
  return v;
}

bool Args::require(std::string_view key) {
  if (has(key)) return true;
  for (const auto& t : typoFor_)
    if (t == key) return false;
  const KeySpec* s = spec(key);
  ctx_.error(cmdLoc(), quoted(command()) + " is missing the required keyword " + quoted(key),
             "add '" + std::string(key) + " " +
                 (s && !s->expects.empty() ? std::string(s->expects) : std::string("VALUE")) +
                 "'");
  return false;
}

bool Args::mistyped(std::string_view key) const {
  for (const auto& t : typoFor_)
    if (t == key) return true;
  return false;
}

bool Args::requireFor(std::string_view key, const Token& owner) {
  if (has(key)) return true;
  if (mistyped(key)) return false;
  const KeySpec* s = spec(key);
  ctx_.error(at(owner), quoted(owner.text) + " needs the keyword " + quoted(key),
             "add '" + std::string(key) + " " +
                 (s && !s->expects.empty() ? std::string(s->expects) : std::string("VALUE")) +
                 "'");
  return false;
}

void Args::notApplicable(std::string_view key, const std::string& context,
                         const std::string& hint) {
  if (const Token* k = keyToken(key))
    ctx_.error(at(*k), "keyword " + quoted(key) + " does not apply to " + context, hint);
}

void Args::unexpected(const Token& t, const std::string& why) {
  ctx_.error(at(t), "unexpected " + describe(t), why);
}

std::optional<double> Args::number(std::string_view key, const Range& r) {
  const Token* v = value(key);
  return v ? numberOf(*v, key, r) : std::nullopt;
}

std::optional<double> Args::numberOf(const Token& t, std::string_view what, const Range& r) {
  if (t.kind != TokKind::Word) {
    ctx_.error(at(t), "expected a number for " + quoted(what) + ", got " + describe(t));
    return std::nullopt;
  }
  return numberOf(t.text, at(t), what, r);
}

std::optional<double> Args::numberOf(std::string_view text, const SourceLoc& loc,
                                     std::string_view what, const Range& r) {
  const NumResult res = parseDecimal(text);
  if (res.status == NumStatus::OutOfRange) {
    ctx_.error(loc, "number " + shown(text) + " for " + quoted(what) + " is out of range",
               "a double holds magnitudes up to about 1.8e308");
    return std::nullopt;
  }
  if (res.status != NumStatus::Ok) {
    std::string lower;
    for (char c : text.substr(0, 16)) lower += static_cast<char>(c | 0x20);
    const bool special = lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos;
    ctx_.error(loc, "expected a number for " + quoted(what) + ", got " + shown(text),
               special ? "NaN and infinity are not allowed" : "numbers are written like 3, 0.5 or 1e-11");
    return std::nullopt;
  }
  if (!r.contains(res.value)) {
    ctx_.error(loc, quoted(what) + " must be " + r.text + ", got " + shown(text), r.why);
    return std::nullopt;
  }
  return res.value;
}

std::optional<std::int64_t> Args::integer(std::string_view key, std::int64_t lo, std::int64_t hi) {
  const Token* v = value(key);
  return v ? integerOf(*v, key, lo, hi) : std::nullopt;
}

std::optional<std::int64_t> Args::integerOf(const Token& t, std::string_view what,
                                            std::int64_t lo, std::int64_t hi) {
  const std::string range = hi == std::numeric_limits<std::int64_t>::max()
                                ? ">= " + std::to_string(lo)
                                : "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (t.kind != TokKind::Word) {
    ctx_.error(at(t), "expected an integer for " + quoted(what) + ", got " + describe(t));
    return std::nullopt;
  }
  const IntResult res = parseInteger(t.text);
  switch (res.status) {
    case NumStatus::NotANumber:
      ctx_.error(at(t), "expected an integer for " + quoted(what) + ", got " + shown(t.text));
      return std::nullopt;
    case NumStatus::NotInteger:
      ctx_.error(at(t), quoted(what) + " must be a whole number, got " + shown(t.text));
      return std::nullopt;
    case NumStatus::OutOfRange:
      ctx_.error(at(t), quoted(what) + " must be " + range + ", got " + shown(t.text));
      return std::nullopt;
    case NumStatus::Ok: break;
  }
  if (res.value < lo || res.value > hi) {
    ctx_.error(at(t), quoted(what) + " must be " + range + ", got " + shown(t.text));
    return std::nullopt;
  }
  return res.value;
}

std::optional<std::vector<double>> Args::components(const Token& t, std::string_view what,
                                                    std::size_t n, const char* shape,
                                                    const Range& eachComponent) {
  if (t.kind != TokKind::Vector) {
    ctx_.error(at(t), "expected a vector " + std::string(shape) + " for " + quoted(what) +
                          ", got " + describe(t),
               "vectors are written in parentheses, e.g. " + std::string(shape));
    return std::nullopt;
  }
  if (t.items.size() != n) {
    ctx_.error(at(t), quoted(what) + " needs " + std::to_string(n) + " components " + shape +
                          ", got " + std::to_string(t.items.size()));
    return std::nullopt;
  }
  std::vector<double> v;
  bool ok = true;
  for (std::size_t k = 0; k < n; ++k) {
    const auto c = numberOf(t.items[k].text, at(t.items[k]),
                            "component " + std::to_string(k + 1) + " of " + std::string(what),
                            eachComponent);
    ok = ok && c.has_value();
    v.push_back(c.value_or(0));
  }
  if (!ok) return std::nullopt;
  return v;
}

std::optional<Vec3> Args::vec3(std::string_view key) {
  const Token* v = value(key);
  return v ? vec3Of(*v, key) : std::nullopt;
}

std::optional<Vec3> Args::vec3(std::string_view key, const Range& eachComponent) {
  const Token* v = value(key);
  return v ? vec3Of(*v, key, eachComponent) : std::nullopt;
}

std::optional<Vec3> Args::vec3Of(const Token& t, std::string_view what, const Range& eachComponent) {
  auto c = components(t, what, 3, "(x,y,z)", eachComponent);
  if (!c) return std::nullopt;
  return Vec3((*c)[0], (*c)[1], (*c)[2]);
}

std::optional<std::array<double, 2>> Args::vec2(std::string_view key) {
  const Token* v = value(key);
  if (!v) return std::nullopt;
  auto c = components(*v, key, 2, "(a,b)");
  if (!c) return std::nullopt;
  return std::array<double, 2>{(*c)[0], (*c)[1]};
}

std::optional<std::size_t> Args::choice(std::string_view key,
                                        const std::vector<std::string>& options) {
  const Token* v = value(key);
  return v ? choiceOf(*v, key, options) : std::nullopt;
}

std::optional<std::size_t> Args::choiceOf(const Token& t, std::string_view what,
                                          const std::vector<std::string>& options) {
  if (t.kind == TokKind::Word)
    for (std::size_t i = 0; i < options.size(); ++i)
      if (options[i] == t.text) return i;
  std::string hint = t.kind == TokKind::Word ? didYouMean(t.text, options) : std::string();
  hint += (hint.empty() ? "" : " ") + std::string("expected one of: ") + joinNames(options);
  ctx_.error(at(t), "invalid value " + describe(t) + " for " + quoted(what), hint);
  return std::nullopt;
}

std::optional<bool> Args::yesNo(std::string_view key) {
  auto c = choice(key, {"yes", "no"});
  if (!c) return std::nullopt;
  return *c == 0;
}

std::optional<std::string> Args::name(std::string_view key) {
  const Token* v = value(key);
  return v ? nameOf(*v, key) : std::nullopt;
}

std::optional<std::string> Args::nameOf(const Token& t, std::string_view what) {
  bool ok = t.kind == TokKind::Word && !t.text.empty();
  for (unsigned char c : t.text)
    ok = ok && c > 0x20 && c < 0x7f && c != ',' && c != '\'' && c != '"';
  if (!ok) {
    ctx_.error(at(t), "expected a name for " + quoted(what) + ", got " + describe(t),
               "names are made of letters, digits and _ - . /");
    return std::nullopt;
  }
  return t.text;
}

const std::vector<Token::Item>* Args::listOf(const Token& t, std::string_view what) {
  if (t.kind != TokKind::List) {
    ctx_.error(at(t), "expected a list {a,b,...} for " + quoted(what) + ", got " + describe(t),
               "lists are written in braces, e.g. {a,b}");
    return nullptr;
  }
  if (t.items.empty()) {
    ctx_.error(at(t), "the list for " + quoted(what) + " is empty");
    return nullptr;
  }
  return &t.items;
}

}  // namespace meltdem::io
