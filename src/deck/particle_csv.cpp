#include "deck/particle_csv.hpp"

#include <array>
#include <cmath>
#include <unordered_map>

#include "config/physical_limits.hpp"
#include "deck/expr.hpp"
#include "deck/lexer.hpp"
#include "deck/lexer_numbers.hpp"
#include "deck/suggest.hpp"

namespace meltdem::io {

namespace {

enum Col { kId, kX, kY, kZ, kVx, kVy, kVz, kRadius, kNumCols };
const std::array<std::string, kNumCols> kColNames{"id", "x", "y", "z", "vx", "vy", "vz", "radius"};

struct Cell {
  std::string_view text;
  int col;  // 1-based column of the cell's first non-blank byte
};

// Splits one row at commas; columns count bytes from the start of the line.
std::vector<Cell> splitRow(std::string_view line) {
  std::vector<Cell> cells;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i < line.size() && line[i] != ',') continue;
    std::size_t b = start;
    while (b < i && isBlank(line[b])) ++b;
    cells.push_back({trim(line.substr(start, i - start)), static_cast<int>(b) + 1});
    start = i + 1;
  }
  return cells;
}

}  // namespace

std::vector<cmd::ReadParticles::Row> parseParticleCsv(std::string_view text,
                                                      const std::string& display,
                                                      DiagSink& diags) {
  std::vector<cmd::ReadParticles::Row> rows;
  const std::size_t errorsBefore = diags.size();
  auto at = [&display](int line, int col) { return SourceLoc{display, line, col}; };
  std::vector<int> colOf;  // header position -> Col, -1 for an unknown column
  std::unordered_map<std::int64_t, int> idLine;
  bool headerOk = true, haveHeader = false;
  int lineNo = 0;
  // A UTF-8 byte order mark (spreadsheets write one) is not part of the first column's name.
  std::size_t pos = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  while (pos <= text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    const std::string_view line = text.substr(pos, nl - pos);
    ++lineNo;
    pos = nl + 1;
    if (trim(line).empty()) {
      if (nl == text.size()) break;
      continue;
    }
    const std::vector<Cell> cells = splitRow(line);
    if (!haveHeader) {
      haveHeader = true;
      std::array<bool, kNumCols> seen{};
      std::vector<std::string> names(kColNames.begin(), kColNames.end());
      for (const Cell& c : cells) {
        int which = -1;
        for (int k = 0; k < kNumCols; ++k)
          if (c.text == kColNames[k]) which = k;
        if (which < 0) {
          std::string hint = didYouMean(c.text, names);
          if (hint.empty()) hint = "columns may be: " + joinNames(names);
          diags.error(at(lineNo, c.col), "unknown column " + shown(c.text) + " in the header", hint);
          headerOk = false;
        } else if (seen[which]) {
          diags.error(at(lineNo, c.col), "column " + shown(c.text) + " appears twice in the header");
          headerOk = false;
        } else {
          seen[which] = true;
        }
        colOf.push_back(which);
      }
      for (int k : {kX, kY, kZ})
        if (!seen[k]) {
          diags.error(at(lineNo, 1), "the header has no column '" + kColNames[k] + "'",
                      "the header must name at least x, y and z");
          headerOk = false;
        }
      if (!headerOk) return rows;  // the rows cannot be read against a broken header
      if (nl == text.size()) break;
      continue;
    }
    if (cells.size() != colOf.size()) {
      const int col = cells.size() > colOf.size() ? cells[colOf.size()].col : static_cast<int>(line.size()) + 1;
      diags.error(at(lineNo, col),
                  "row has " + std::to_string(cells.size()) + " cells but the header has " +
                      std::to_string(colOf.size()) + " columns");
      if (nl == text.size()) break;
      continue;
    }
    cmd::ReadParticles::Row row;
    bool ok = true;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const Cell& c = cells[i];
      const int which = colOf[i];
      const std::string& name = kColNames[which];
      if (which == kId) {
        const IntResult r = parseInteger(c.text);
        if (r.status != NumStatus::Ok || r.value < 0) {
          diags.error(at(lineNo, c.col), "expected a non-negative integer id in column 'id', got " + shown(c.text));
          ok = false;
        } else if (r.value > limits::kMaxParticleId) {
          diags.error(at(lineNo, c.col), "particle id " + std::to_string(r.value) + " is above the largest id a file may give, 2^62 = " +
                                             std::to_string(limits::kMaxParticleId),
                      "number the particles from 1 (the ids later particles get follow the largest), or leave the id column out");
          ok = false;
        } else if (auto [it, fresh] = idLine.emplace(r.value, lineNo); !fresh) {
          diags.error(at(lineNo, c.col), "duplicate particle id " + std::to_string(r.value),
                      "first used on line " + std::to_string(it->second));
          ok = false;
        } else {
          row.id = r.value;
        }
        continue;
      }
      const NumResult r = parseDecimal(c.text);
      if (r.status != NumStatus::Ok) {
        diags.error(at(lineNo, c.col),
                    (r.status == NumStatus::OutOfRange ? "number out of range in column '"
                                                       : "expected a number in column '") +
                        name + "', got " + shown(c.text));
        ok = false;
        continue;
      }
      // The same physical ranges as a deck value (config/physical_limits.hpp).
      const bool isSpeed = which == kVx || which == kVy || which == kVz;
      const double bound = isSpeed ? limits::kMaxSpeed : limits::kMaxLength;
      if (!(std::abs(r.value) <= bound)) {
        diags.error(at(lineNo, c.col), "'" + name + "' must be within +-" + formatNumber(bound) + (isSpeed ? " m/s" : " m") + ", got " + shown(c.text),
                    "the physical range of this quantity: check the value and its unit (SI)");
        ok = false;
        continue;
      }
      switch (which) {
        case kX: case kY: case kZ: row.x[which - kX] = r.value; break;
        case kVx: case kVy: case kVz: row.v[which - kVx] = r.value; break;
        default:
          if (r.value <= 0 || r.value > limits::kMaxLength) {
            diags.error(at(lineNo, c.col), "radius must be in (0, " + formatNumber(limits::kMaxLength) + "] m, got " + shown(c.text));
            ok = false;
          }
          row.radius = r.value;
      }
    }
    if (ok) rows.push_back(row);
    if (nl == text.size()) break;
  }
  if (!haveHeader) {
    diags.error(at(1, 1), "particle file is empty", "the first row must name the columns, e.g. x,y,z");
  } else if (rows.empty() && diags.size() == errorsBefore) {
    diags.error(at(lineNo, 1), "particle file has a header but no particle rows");
  }
  return rows;
}

}  // namespace meltdem::io
