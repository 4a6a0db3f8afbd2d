#include "sim/thermo_units.hpp"

#include "config/thermo_columns.hpp"

namespace meltdem {

namespace {
std::string quoted(const std::string& field) {
  if (field.find_first_of(",\"\n") == std::string::npos) return field;
  std::string out = "\"";
  for (char ch : field) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}
}  // namespace

ColumnDoc describeColumn(const std::string& name) {
  const cmd::ThermoColumnInfo* c = cmd::findColumn(name);
  if (!c) return {name, "", ""};
  return {name, c->unit, c->meaning};
}

std::string thermoUnitsText(const std::vector<ColumnDoc>& columns) {
  std::string out = "column,unit,meaning\n";
  for (const ColumnDoc& c : columns) out += quoted(c.name) + "," + quoted(c.unit) + "," + quoted(c.meaning) + "\n";
  return out;
}

std::string unitsFileOf(const std::string& csvName) {
  const std::string ext = ".csv";
  const bool csv = csvName.size() > ext.size() && csvName.compare(csvName.size() - ext.size(), ext.size(), ext) == 0;
  return (csv ? csvName.substr(0, csvName.size() - ext.size()) : csvName) + ".units";
}

}  // namespace meltdem
