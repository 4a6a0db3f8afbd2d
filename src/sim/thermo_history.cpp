#include "sim/thermo_history.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace meltdem {

namespace {
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

ThermoFile thermoFileAt(const std::string& outDir, std::int64_t step) {
  ThermoFile best{"thermo.csv", 0, false};
  std::error_code ec;
  best.exists = std::filesystem::is_regular_file(std::filesystem::path(outDir) / best.name, ec);
  for (std::filesystem::directory_iterator it(outDir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.size() <= 11 || n.rfind("thermo_", 0) != 0 || n.substr(n.size() - 4) != ".csv") continue;
    const std::string digits = n.substr(7, n.size() - 11);
    if (digits.empty() || digits.size() > 18 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::int64_t from = std::stoll(digits);
    if (from <= step && (from > best.from || !best.exists)) best = {n, from, true};
  }
  return best;
}

ThermoHistory keepThermoRowsUpTo(const std::string& path, const std::string& header, std::int64_t lastStep, bool rewritten,
                                 const std::string& marker) {
  ThermoHistory h;
  std::ifstream in(path, std::ios::binary);
  if (!in) return h;
  std::string line;
  if (!std::getline(in, line) || line != header) return h;
  const std::vector<std::string> names = fields(header);
  std::size_t stepCol = names.size();
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == "step") stepCol = k;
  std::string kept = header + "\n";
  std::size_t lastRowAt = std::string::npos;  // where the last kept row starts, when its step is lastStep
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline: a row cut short
    if (!line.empty() && line[0] == '#') {
      kept += line + "\n";
      continue;
    }
    const std::vector<std::string> f = fields(line);
    if (f.size() != names.size()) break;
    if (stepCol < f.size()) {
      char* end = nullptr;
      const long long step = std::strtoll(f[stepCol].c_str(), &end, 10);
      if (end == f[stepCol].c_str() || step > lastStep) break;
      lastRowAt = step == lastStep ? kept.size() : std::string::npos;
    }
    kept += line + "\n";
  }
  if (in.bad()) {
    h.error = "cannot read " + path;
    return h;
  }
  in.close();
  if (rewritten && lastRowAt != std::string::npos) kept.resize(lastRowAt);
  kept += marker + "\n";
  const std::string tmp = path + ".resume_tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << kept;
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      h.error = "cannot write " + tmp;
      return h;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    h.error = "cannot replace " + path + " (" + ec.message() + ")";
    return h;
  }
  h.kept = true;
  return h;
}

}  // namespace meltdem
