#pragma once
// Arithmetic of `variable NAME equal EXPR` and `--var NAME=EXPR`. Contract:
//   + - * / ^ or ** (right associative, binds tighter than unary minus: -2^2 = -4), unary +/-,
//   parentheses, comparisons < <= > >= == != (1 or 0, no chains), COND ? A : B (only the
//   branch taken is evaluated), sqrt exp log sin cos tan abs floor ceil, pow(x, y),
//   min/max(x, y, ...), the constant pi, decimal numbers, and variables by bare name (a
//   name may hold dots: id_heat.molten_mass). Every intermediate must be finite (1/0,
//   log(-1), 1e999 are errors).
//   Nesting deeper than kMaxExprDepth is an error, so no input can exhaust the stack.
// Errors carry the byte offset in the expression text of the offending token.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace meltdem::io {

inline constexpr int kMaxExprDepth = 200;

struct ExprError {
  std::size_t off = 0;
  std::string message, hint;
  bool silent = false;  // refers to a variable whose own definition already failed
};

// Variables known so far; a nullopt value marks one whose definition failed (its uses
// fail silently instead of cascading).
using VarTable = std::map<std::string, std::optional<double>, std::less<>>;

std::variant<double, ExprError> evaluateExpr(std::string_view text, const VarTable& vars);

// True for names the expression language reserves (pi and the functions).
bool isReservedName(std::string_view name);
bool isIdentifier(std::string_view name);

// Text substituted for ${NAME}: exact integers (|v| < 1e18) without exponent or decimals,
// anything else with the fewest digits that read back to the same double.
std::string formatNumber(double v);

}  // namespace meltdem::io
