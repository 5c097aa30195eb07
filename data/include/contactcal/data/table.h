// Measured series: a CSV file with a unit-tagged header, read with fast-cpp-csv-parser and
// converted to SI.
//
//   # surface: Si untreated               <- metadata (text)
//   # rms_roughness[nm]: 0.3              <- metadata with a unit (converted to SI)
//   normal_load[uN],lateral_force[uN],lateral_force_sigma[uN]
//   3,1.9,0.1
//
// A column NAME_sigma holds the standard deviation of NAME, in a unit of the same dimension.
// Fields are separated by commas; a header without commas may use semicolons instead (then "1,5"
// is a decimal comma: the CSV of spreadsheets in such locales) or tabs. A field may be quoted
// ("normal_load[uN]", RFC 4180).
// Every problem is an InputError "FILE:LINE:COLUMN: what was expected, what was found".
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "contactcal/data/units.h"

namespace contactcal {

struct TableColumn {
  std::string name;
  Unit unit;                  // as written in the header
  std::vector<double> values;  // SI
  std::vector<double> sigma;   // SI; empty when the file has no NAME_sigma column
  int file_column = 0;         // 1-based, for messages
};

struct Table {
  std::string source;                            // the file name
  std::map<std::string, std::string> metadata;   // "# key: value" lines, text as written
  std::map<std::string, double> metadata_si;     // "# key[unit]: number" lines, in SI
  std::map<std::string, Unit> metadata_unit;     // the unit each of those was written in
  std::map<std::string, int> metadata_line;      // line of each key, for messages
  std::vector<TableColumn> columns;
  std::vector<int> row_lines;                    // the file line of each row

  std::size_t rows() const { return row_lines.size(); }
  const TableColumn* find(const std::string& name) const;
  // The column `name`, which must have the dimension of `si_unit`; InputError naming the file
  // and the header otherwise.
  const TableColumn& require(const std::string& name, const std::string& si_unit) const;
  // A number from the metadata (in SI, dimension of si_unit), or the fallback; InputError if it is
  // required and missing, if its line gives no unit, or if its unit is not of si_unit's dimension.
  double metadata_number(const std::string& key, const std::string& si_unit,
                         std::optional<double> fallback = std::nullopt) const;
  // "FILE:LINE:COLUMN" of a value of `column` in row `row`.
  std::string where(const TableColumn& column, std::size_t row) const;
};

// Header fields of an instrument's export as written, each mapped to the NAME[UNIT] it stands for
// ("Load (uN)" -> "normal_load[uN]"): the export is read as if its header said NAME[UNIT] there.
// Every field named must be in the header.
using ColumnNames = std::map<std::string, std::string>;
// Maps the header field `field` to `meaning`; InputError prefixed by `where` unless `meaning` is
// NAME[UNIT] with a known unit and `field` is not mapped already (the --column option and a
// campaign's "columns" both build their mapping through it).
void add_column_name(ColumnNames& columns, const std::string& meaning, const std::string& field,
                     const std::string& where);

Table read_table(const std::string& path, const ColumnNames& columns = {});
// The same from text in memory (tests, fuzzing); `source` names it in messages.
Table parse_table(const std::string& text, const std::string& source,
                  const ColumnNames& columns = {});

}  // namespace contactcal
