#pragma once
// Keyword-value reading shared by all command parsers. Contract: the constructor splits a
// command line into `positional` leading values and `keyword value...` pairs (any order),
// reporting unknown keywords (with "did you mean"), duplicates and missing values at the
// offending word. The typed getters then convert a keyword's value, reporting a wrong type
// or an out-of-range value at the value (or at the bad component of a vector) and
// returning nullopt; a getter never reports a keyword that is simply absent — require()
// does that, once, at the command word. Nothing here throws except TooManyErrors.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "deck/command_parsers_context.hpp"

namespace meltdem::io {

// A numeric range with the words that describe it ("> 0", "in (0, 1]").
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool loOpen = false, hiOpen = false;
  std::string text;  // empty: any finite number
  std::string why;   // the note of an out-of-range error (what the bound protects)
  bool contains(double v) const {
    return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
  }
};
Range anyNumber();
Range positive();
Range nonNegative();
Range openClosed(double lo, double hi);  // (lo, hi]
Range openOpen(double lo, double hi);    // (lo, hi)
// The physical ranges of config/physical_limits.hpp, with their units in the words.
Range lengthRange();         // |x| <= kMaxLength (coordinates)
Range positiveLength();      // (0, kMaxLength] (radii, skins)
Range densityRange();        // (0, kMaxDensity]
Range modulusRange();        // (0, kMaxModulus]
Range speedRange();          // |v| <= kMaxSpeed per component
Range angularSpeedRange();   // |w| <= kMaxAngularSpeed per component
Range massRange();           // [0, kMaxMass]
Range temperatureRange();    // (0, kMaxTemperature]
Range temperatureOrZero();   // [0, kMaxTemperature] (a surroundings' temperature may be 0 K)
Range speedBound();          // (0, kMaxSpeed] (a characteristic speed)
Range conductivityRange();   // (0, kMaxConductivity]
Range htcRange();            // [0, kMaxHeatTransferCoefficient]
Range specificHeatRange();   // (0, kMaxSpecificHeat]
Range heatCapacityRange();   // (0, kMaxHeatCapacity] (J/K, a whole body's)
Range latentHeatRange();     // (0, kMaxLatentHeat]
Range powerRange();          // |P| <= kMaxPower
Range viscosityRange();      // (0, kMaxViscosity]
Range positiveMass(const char* unit);  // (0, kMaxMass] in `unit` (kg, kg/s)
Range areaRange();           // (0, kMaxLength^2]
Range volumeRange();         // (0, kMaxLength^3]

struct KeySpec {
  std::string_view name;
  int arity = 1;  // value tokens; -1: every token up to the next keyword; 0: a flag
  std::string_view expects = {};  // for "missing value" hints: "a number > 0"
};

class Args {
 public:
  Args(ParseContext& ctx, const CommandLine& cl, int positional, std::vector<KeySpec> keys,
       std::vector<std::string_view> positionalLabels = {});

  const std::string& command() const { return cl_.tokens[0].text; }
  SourceLoc cmdLoc() const { return at(cl_.tokens[0]); }
  SourceLoc at(const Token& t) const { return cl_.line.loc(t.off); }
  SourceLoc at(const Token::Item& it) const { return cl_.line.loc(it.off); }
  const std::string& baseDir() const { return cl_.baseDir; }

  const Token* pos(int i) const;  // nullptr when missing (already reported)
  bool has(std::string_view key) const { return find(key) != nullptr; }
  const Token* keyToken(std::string_view key) const;
  const Token* value(std::string_view key) const;         // first value token
  std::vector<const Token*> values(std::string_view key) const;

  // Reports "missing required keyword" at the command word when `key` is absent.
  bool require(std::string_view key);
  // Same for a keyword that `owner` (a flag such as ranz_marshall) needs: reported at owner.
  bool requireFor(std::string_view key, const Token& owner);
  // True when an unknown keyword was taken to be a misspelling of `key` (already reported).
  bool mistyped(std::string_view key) const;
  // Reports that `key` cannot be used here (e.g. `radius` for a block region).
  void notApplicable(std::string_view key, const std::string& context, const std::string& hint);

  std::optional<double> number(std::string_view key, const Range& r);
  std::optional<std::int64_t> integer(std::string_view key, std::int64_t lo, std::int64_t hi);
  std::optional<Vec3> vec3(std::string_view key);
  std::optional<Vec3> vec3(std::string_view key, const Range& eachComponent);
  std::optional<std::array<double, 2>> vec2(std::string_view key);
  std::optional<std::size_t> choice(std::string_view key,
                                    const std::vector<std::string>& options);
  std::optional<bool> yesNo(std::string_view key);
  std::optional<std::string> name(std::string_view key);  // an id or a file name

  // Token-level conversions (for positional values and list items); `what` names the value.
  std::optional<double> numberOf(const Token& t, std::string_view what, const Range& r);
  std::optional<double> numberOf(std::string_view text, const SourceLoc& loc,
                                 std::string_view what, const Range& r);
  std::optional<std::int64_t> integerOf(const Token& t, std::string_view what,
                                        std::int64_t lo, std::int64_t hi);
  std::optional<Vec3> vec3Of(const Token& t, std::string_view what, const Range& eachComponent = Range{});
  std::optional<std::size_t> choiceOf(const Token& t, std::string_view what,
                                      const std::vector<std::string>& options);
  std::optional<std::string> nameOf(const Token& t, std::string_view what);
  const std::vector<Token::Item>* listOf(const Token& t, std::string_view what);

  // Extra value tokens after `key`'s values are reported by the caller via this.
  void unexpected(const Token& t, const std::string& why);

 private:
  struct Entry {
    std::string_view name;
    std::size_t keyTok;
    std::vector<std::size_t> vals;
    bool valueMissing = false;
  };
  const Entry* find(std::string_view key) const;
  const KeySpec* spec(std::string_view word) const;
  std::string expectedNumber(const Range& r) const;
  std::optional<std::vector<double>> components(const Token& t, std::string_view what,
                                                std::size_t n, const char* shape,
                                                const Range& eachComponent = Range{});

  ParseContext& ctx_;
  const CommandLine& cl_;
  std::vector<KeySpec> keys_;
  std::vector<std::optional<std::size_t>> positional_;
  std::vector<Entry> entries_;
  std::vector<std::string> typoFor_;  // keywords an unknown keyword was taken to mean
};

}  // namespace meltdem::io
