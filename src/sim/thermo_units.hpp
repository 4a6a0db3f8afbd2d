#pragma once
// thermo.units, the sidecar of each log CSV (thermo.csv -> thermo.units, thermo_STEP.csv ->
// thermo_STEP.units): one row per column of that CSV, in its order, "column,unit,meaning",
// a CSV with a header that pandas reads as it is. A name outside .csv keeps globs of
// thermo*.csv to the logs.
#include <string>
#include <vector>

namespace meltdem {

struct ColumnDoc {
  std::string name, unit, meaning;
};

// The unit and meaning of a run or module column (config/thermo_columns.hpp); "" for a name
// the table does not hold.
ColumnDoc describeColumn(const std::string& name);

// The file's text, quoted where a field holds a comma or a quote.
std::string thermoUnitsText(const std::vector<ColumnDoc>& columns);

// thermo.csv -> thermo.units, thermo_30.csv -> thermo_30.units.
std::string unitsFileOf(const std::string& csvName);

}  // namespace meltdem
