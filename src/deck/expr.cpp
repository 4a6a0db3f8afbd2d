#include "deck/expr.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <vector>

#include "deck/lexer_numbers.hpp"
#include "deck/suggest.hpp"

namespace meltdem::io {

namespace {

constexpr double kPi = 3.14159265358979323846;
struct FunctionInfo {
  const char* name;
  int minArgs, maxArgs;  // maxArgs -1: any number from minArgs on
};
const FunctionInfo kFunctions[] = {{"sqrt", 1, 1},  {"exp", 1, 1},   {"log", 1, 1},  {"sin", 1, 1},
                                   {"cos", 1, 1},   {"tan", 1, 1},   {"abs", 1, 1},  {"floor", 1, 1},
                                   {"ceil", 1, 1},  {"pow", 2, 2},   {"min", 2, -1}, {"max", 2, -1}};

bool isIdentStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool isIdentChar(char c) { return isIdentStart(c) || (c >= '0' && c <= '9'); }

struct Fail {
  ExprError e;
};

// Recursive descent; errors unwind as Fail so every rule stays a plain value function.
class Parser {
 public:
  Parser(std::string_view t, const VarTable& v) : t_(t), vars_(v) {}

  double parseAll() {
    skip();
    if (pos_ >= t_.size()) fail(pos_, "empty expression", "write a number or a formula");
    const double v = conditional();
    skip();
    if (pos_ < t_.size())
      fail(pos_, "unexpected " + shown(t_.substr(pos_, 1)) + " in expression",
           "expected an operator (+ - * / ^ ** < <= > >= == != ? :) or the end of the expression");
    return v;
  }

 private:
  [[noreturn]] void fail(std::size_t off, std::string msg, std::string hint = {},
                         bool silent = false) {
    throw Fail{ExprError{off, std::move(msg), std::move(hint), silent}};
  }
  void skip() {
    while (pos_ < t_.size() && (t_[pos_] == ' ' || t_[pos_] == '\t' || t_[pos_] == '\r'))
      ++pos_;
  }
  bool eat(char c) {
    skip();
    if (pos_ < t_.size() && t_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  bool eat(std::string_view op) {
    skip();
    if (t_.substr(pos_, op.size()) != op) return false;
    pos_ += op.size();
    return true;
  }
  // Inside the branch a conditional does not take, the text is parsed (its syntax and names
  // must be right) but not evaluated: log(x) under x > 0 ? ... : 0 does not fail for x <= 0.
  bool live() const { return dry_ == 0; }
  double finite(double v, std::size_t at, const char* what) {
    if (live() && !std::isfinite(v))
      fail(at, std::string(what) + " gives a non-finite result", "check the operands");
    return v;
  }

  // COND ? A : B (right associative), COND true when non-zero.
  double conditional() {
    const double c = comparison();
    if (!eat('?')) return c;
    const bool take = c != 0;
    const double a = branch(take);
    if (!eat(':')) fail(pos_, "'?' needs its ':'", "write COND ? A : B");
    const double b = branch(!take);
    return take ? a : b;
  }
  double branch(bool taken) {
    if (taken) return conditional();
    ++dry_;
    const double v = conditional();
    --dry_;
    return v;
  }
  // A < B, <=, >, >=, ==, !=: 1 when true, 0 when false (no chains: a < b < c is an error).
  double comparison() {
    const double a = expr();
    for (const char* op : {"<=", ">=", "==", "!=", "<", ">"}) {
      if (!eat(std::string_view(op))) continue;
      const double b = expr();
      skip();
      if (pos_ < t_.size() && (t_[pos_] == '<' || t_[pos_] == '>' || t_.substr(pos_, 2) == "==" || t_.substr(pos_, 2) == "!="))
        fail(pos_, "comparisons do not chain", "write (a < b) * (b < c) for both");
      const std::string_view o(op);
      const bool r = o == "<=" ? a <= b : o == ">=" ? a >= b : o == "==" ? a == b : o == "!=" ? a != b : o == "<" ? a < b : a > b;
      return r ? 1.0 : 0.0;
    }
    return a;
  }
  double expr() {
    double v = term();
    for (;;) {
      skip();
      const std::size_t at = pos_;
      if (eat('+')) v = finite(v + term(), at, "'+'");
      else if (eat('-')) v = finite(v - term(), at, "'-'");
      else return v;
    }
  }
  double term() {
    double v = unary();
    for (;;) {
      skip();
      const std::size_t at = pos_;
      if (eat('*')) {
        v = finite(v * unary(), at, "'*'");
      } else if (eat('/')) {
        const double d = unary();
        if (live() && d == 0) fail(at, "division by zero", "the divisor evaluates to 0");
        v = finite(v / d, at, "'/'");
      } else {
        return v;
      }
    }
  }
  double unary() {
    struct Depth {
      int& d;
      explicit Depth(int& x) : d(++x) {}
      ~Depth() { --d; }
    } guard(depth_);
    skip();
    if (depth_ > kMaxExprDepth)
      fail(pos_, "expression nested too deeply",
           "at most " + std::to_string(kMaxExprDepth) + " levels of nesting are allowed");
    if (eat('-')) return -unary();
    if (eat('+')) return unary();
    return power();
  }
  double power() {
    const double base = primary();
    skip();
    const std::size_t at = pos_;
    if (!eat('^') && !eat(std::string_view("**"))) return base;
    const double ex = unary();  // right associative; the exponent may carry a sign
    return raise(base, ex, at, "'^'");
  }
  double raise(double base, double ex, std::size_t at, const char* what) {
    if (live() && base == 0 && ex < 0) fail(at, "0 raised to a negative power", "the base evaluates to 0");
    const double v = std::pow(base, ex);
    if (live() && std::isnan(v)) fail(at, std::string(what) + " of a negative base needs an integer exponent");
    return finite(v, at, what);
  }
  double primary() {
    skip();
    const std::size_t at = pos_;
    if (pos_ >= t_.size()) fail(at, "expression ends early", "expected a number, a name or '('");
    const char c = t_[pos_];
    if (c == '(') {
      ++pos_;
      const double v = conditional();
      if (!eat(')')) fail(at, "unclosed '('", "add the matching ')'");
      return v;
    }
    if ((c >= '0' && c <= '9') || c == '.') {
      const std::size_t n = decimalPrefix(t_.substr(pos_));
      if (n == 0) fail(at, "malformed number", "numbers are written like 3, 0.5 or 1e-11");
      const NumResult r = parseDecimal(t_.substr(pos_, n));
      if (r.status == NumStatus::OutOfRange)
        fail(at, "number " + shown(t_.substr(pos_, n)) + " is out of range",
             "a double holds magnitudes up to about 1.8e308");
      pos_ += n;
      if (pos_ < t_.size() && isIdentChar(t_[pos_]))
        fail(pos_, "unexpected " + shown(t_.substr(pos_, 1)) + " after a number");
      return r.value;
    }
    if (isIdentStart(c)) {
      // A log value's name may hold dots between its parts (id_heat.molten_mass).
      std::size_t e = pos_;
      while (e < t_.size() && (isIdentChar(t_[e]) || (t_[e] == '.' && e + 1 < t_.size() && isIdentStart(t_[e + 1])))) ++e;
      const std::string_view name = t_.substr(pos_, e - pos_);
      pos_ = e;
      skip();
      const bool call = pos_ < t_.size() && t_[pos_] == '(';
      for (const FunctionInfo& f : kFunctions) {
        if (name != f.name) continue;
        if (!call) fail(at, "function " + shown(name) + " needs '('", std::string("write ") + f.name + (f.minArgs == 1 ? "(x)" : "(x, y)"));
        return function(f, at);
      }
      if (call) {
        std::vector<std::string> fs;
        for (const FunctionInfo& f : kFunctions) fs.emplace_back(f.name);
        std::string hint = didYouMean(name, fs);
        if (hint.empty()) hint = "functions are: " + joinNames(fs);
        fail(at, "unknown function " + shown(name), hint);
      }
      if (name == "pi") return kPi;
      auto it = vars_.find(name);
      if (it == vars_.end()) {
        std::vector<std::string> names;
        for (const auto& kv : vars_) names.push_back(kv.first);
        names.push_back("pi");
        std::string hint = didYouMean(name, names);
        if (hint.empty()) hint = "define it first with 'variable " + std::string(name) + " equal ...'";
        fail(at, "undefined variable " + shown(name), hint);
      }
      if (!it->second) fail(at, "", "", true);
      return *it->second;
    }
    fail(at, "unexpected " + shown(t_.substr(pos_, 1)) + " in expression",
         "expected a number, a name or '('");
  }
  double function(const FunctionInfo& info, std::size_t at) {
    const std::string_view f = info.name;
    eat('(');
    std::vector<double> args{conditional()};
    while (eat(',')) args.push_back(conditional());
    if (!eat(')')) fail(pos_, "missing ')' after the arguments of " + std::string(f));
    const int n = static_cast<int>(args.size());
    if (n < info.minArgs || (info.maxArgs >= 0 && n > info.maxArgs))
      fail(at, std::string(f) + " takes " +
                   (info.maxArgs < 0 ? "at least " + std::to_string(info.minArgs) : std::to_string(info.minArgs)) +
                   " argument(s), got " + std::to_string(n));
    const double x = args[0];
    if (f == "min") return *std::min_element(args.begin(), args.end());
    if (f == "max") return *std::max_element(args.begin(), args.end());
    if (f == "pow") return raise(x, args[1], at, "pow");
    if (f == "sqrt") {
      if (live() && x < 0) fail(at, "sqrt of a negative number", "the argument evaluates to " + formatNumber(x));
      return std::sqrt(x);
    }
    if (f == "log") {
      if (live() && x <= 0) fail(at, "log of a number <= 0", "the argument evaluates to " + formatNumber(x));
      return std::log(x);
    }
    if (f == "exp") return finite(std::exp(x), at, "exp");
    if (f == "sin") return std::sin(x);
    if (f == "cos") return std::cos(x);
    if (f == "tan") return finite(std::tan(x), at, "tan");
    if (f == "abs") return std::fabs(x);
    if (f == "floor") return std::floor(x);
    return std::ceil(x);
  }

  std::string_view t_;
  const VarTable& vars_;
  std::size_t pos_ = 0;
  int depth_ = 0, dry_ = 0;
};

}  // namespace

std::variant<double, ExprError> evaluateExpr(std::string_view text, const VarTable& vars) {
  try {
    return Parser(text, vars).parseAll();
  } catch (const Fail& f) {
    return f.e;
  }
}

bool isReservedName(std::string_view name) {
  if (name == "pi") return true;
  for (const FunctionInfo& f : kFunctions)
    if (name == f.name) return true;
  return false;
}

bool isIdentifier(std::string_view name) {
  if (name.empty() || !isIdentStart(name[0])) return false;
  for (char c : name)
    if (!isIdentChar(c)) return false;
  return true;
}

std::string formatNumber(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e18) return std::to_string(static_cast<long long>(v));
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("nan");
}

}  // namespace meltdem::io
