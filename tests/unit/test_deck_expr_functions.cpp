// The expression functions, operators and conditionals of variable ... equal EXPR against
// Python's value of the same formula (/usr/bin/python3 3.11, math module, printed with repr:
// the shortest text of the double). Tolerance: 2 ulp relative; both call glibc's libm, but a
// compiler may fold or reorder a product, so the last bit is not promised.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>

#include "deck/expr.hpp"

using namespace meltdem;

namespace {
struct Case {
  const char* expr;
  double python;
};

// x = 0.7, y = -2.3, id_heat.molten_mass = 0.25, id_heat.liquid_mass = 2.0 in Python too.
const Case kCases[] = {
    {"tan(0.7)", 0.8422883804630794},
    {"abs(-2.3)", 2.3},
    {"floor(-2.3)", -3.0},
    {"ceil(-2.3)", -2.0},
    {"ceil(2.0000001)", 3.0},
    {"min(3, -1.5, 2)", -1.5},
    {"max(3, -1.5, 2)", 3.0},
    {"pow(1.7, 2.5)", 3.7680989902071307},
    {"1.7 ** 2.5", 3.7680989902071307},
    {"2 ** 3 ** 2", 512.0},
    {"-2 ** 2", -4.0},
    {"sqrt(2) * exp(0.3) / log(7)", 0.9810260940822577},
    {"x > 0.5 ? log(x) : -1", -0.35667494393873245},
    {"y > 0 ? log(y) : y * y", 5.289999999999999},  // the branch not taken is not evaluated: no log(-2.3) error
    {"x <= 0.7 ? 1 : 2", 1.0},
    {"x == 0.7", 1.0},
    {"x != 0.7", 0.0},
    {"y < x ? y > -3 ? 10 : 20 : 30", 10.0},
    {"id_heat.molten_mass / max(id_heat.liquid_mass, 1e-9)", 0.125},
};
}  // namespace

TEST(DeckExprFunctions, AgreeWithPython) {
  const io::VarTable vars = {{"x", 0.7}, {"y", -2.3}, {"id_heat.molten_mass", 0.25}, {"id_heat.liquid_mass", 2.0}};
  for (const Case& c : kCases) {
    const auto r = io::evaluateExpr(c.expr, vars);
    ASSERT_TRUE(std::holds_alternative<double>(r)) << c.expr << ": " << std::get<io::ExprError>(r).message;
    const double got = std::get<double>(r);
    EXPECT_NEAR(got, c.python, 2 * DBL_EPSILON * std::fabs(c.python)) << c.expr;
  }
}

TEST(DeckExprFunctions, MisuseIsRefusedAtItsToken) {
  auto err = [](const char* e) {
    const auto r = io::evaluateExpr(e, {{"x", 1.0}});
    return std::holds_alternative<io::ExprError>(r) ? std::get<io::ExprError>(r) : io::ExprError{9999, "none", "", false};
  };
  EXPECT_EQ(err("min(1)").off, 0u);
  EXPECT_NE(err("min(1)").message.find("at least 2"), std::string::npos) << err("min(1)").message;
  EXPECT_NE(err("pow(1, 2, 3)").message.find("takes 2"), std::string::npos);
  EXPECT_EQ(err("x > 0 ? 1").off, 9u);  // the missing ':'
  EXPECT_EQ(err("1 < 2 < 3").off, 6u);  // no chains
  EXPECT_EQ(err("x > 2 ? 1 : log(-1)").off, 12u);  // the branch taken is evaluated
  EXPECT_EQ(err("x > 0 ? 1 : nope").off, 12u);     // names are checked in either branch
  EXPECT_EQ(err("tna(1)").hint, "did you mean 'tan'?");
  EXPECT_EQ(err("pow(0, -1)").off, 0u);
}
