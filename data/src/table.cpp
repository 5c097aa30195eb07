#include "contactcal/data/table.h"

#define CSV_IO_NO_THREAD_READ
// fast-cpp-csv-parser copies the file name with strncpy into a fixed buffer; GCC 12 flags that
// inside its inlined next_line(). The truncation is the library's intent (error messages only).
#pragma GCC diagnostic ignored "-Wstringop-truncation"
#include <libfccp/csv.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "contactcal/contact/error.h"
#include "contactcal/contact/parameters.h"

namespace contactcal {
namespace {

std::string trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r'))
    text.remove_suffix(1);
  return std::string(text);
}

// How a table separates its fields: a comma, unless the header has none and has semicolons (the
// CSV that spreadsheets write in locales with a decimal comma, e.g. Excel in German or French,
// where "1,5" is one and a half) or tabs (instrument text exports).
struct Dialect {
  char separator = ',';
  bool decimal_comma = false;  // only with semicolons, where a comma cannot separate fields
};

Dialect dialect_of(std::string_view header) {
  bool quoted = false, comma = false, semicolon = false, tab = false;
  for (const char c : header) {
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    comma = comma || c == ',';
    semicolon = semicolon || c == ';';
    tab = tab || c == '\t';
  }
  if (comma || !(semicolon || tab)) return {};
  return semicolon ? Dialect{';', true} : Dialect{'\t', false};
}

// The fields of one line (RFC 4180 quoting: a field in double quotes may hold the separator, and
// "" inside it is one quote), trimmed. `where(column)` names a field for messages.
template <class Where>
std::vector<std::string> split_fields(std::string_view line, char separator, const Where& where) {
  std::vector<std::string> fields;
  std::size_t k = 0;
  while (true) {
    const int column = static_cast<int>(fields.size()) + 1;
    while (k < line.size() && line[k] != separator && (line[k] == ' ' || line[k] == '\t')) ++k;
    std::string field;
    if (k < line.size() && line[k] == '"') {
      for (++k;; ++k) {
        if (k == line.size())
          throw InputError(where(column) + ": a quoted field runs to the end of the line: expected "
                           "a closing \" (a field cannot span lines)");
        if (line[k] == '"') {
          if (k + 1 < line.size() && line[k + 1] == '"') {
            field += '"';
            ++k;
            continue;
          }
          ++k;
          break;
        }
        field += line[k];
      }
      while (k < line.size() && line[k] != separator && (line[k] == ' ' || line[k] == '\t' ||
                                                         line[k] == '\r'))
        ++k;
      if (k < line.size() && line[k] != separator)
        throw InputError(where(column) + ": expected a separator after the closing quote, found \"" +
                         std::string(line.substr(k, 1)) + "\"");
      fields.push_back(std::move(field));
    } else {
      const std::size_t end = std::min(line.find(separator, k), line.size());
      fields.push_back(trim(line.substr(k, end - k)));
      k = end;
    }
    if (k >= line.size()) return fields;
    ++k;  // the separator
  }
}

// The cell with its commas read as decimal points.
std::string comma_as_point(std::string cell) {
  std::replace(cell.begin(), cell.end(), ',', '.');
  return cell;
}

// A cell as a number: with a decimal comma in semicolon-separated tables ("1,5" is 1.5). A
// thousands dot, "1.234,5", is refused: read with the comma as a point it has two points.
bool parse_cell(const std::string& cell, const Dialect& dialect, double& number) {
  return parse_double(dialect.decimal_comma ? comma_as_point(cell) : cell, number);
}

// What a cell that is not a number was expected to be, with a hint when a decimal comma is the
// likely cause.
std::string not_a_number(const std::string& what, const std::string& cell, const Dialect& dialect) {
  std::string message = what + ": expected a finite number, found \"" + cell + "\"";
  double ignored = 0.0;
  if (!dialect.decimal_comma && cell.find(',') != std::string::npos &&
      parse_double(comma_as_point(cell), ignored))
    message += " (a decimal comma is read only in tables separated by semicolons; write a "
               "decimal point)";
  return message;
}

// "name[unit]" -> name, unit; InputError when the brackets are missing.
std::pair<std::string, std::string> split_name_unit(const std::string& field, const std::string& where) {
  const auto open = field.find('[');
  const auto close = field.rfind(']');
  if (open == std::string::npos || close == std::string::npos || close < open ||
      close != field.size() - 1)
    throw InputError(where + ": expected NAME[UNIT] (e.g. normal_load[uN], [1] if dimensionless), "
                     "found \"" + field + "\"");
  const std::string name = trim(field.substr(0, open));
  if (name.empty()) throw InputError(where + ": a column name is empty in \"" + field + "\"");
  return {name, field.substr(open + 1, close - open - 1)};
}

// Whether a header field is NAME[UNIT] with a known unit.
bool is_column_header(const std::string& field) {
  try {
    const auto [name, unit_text] = split_name_unit(field, "");
    parse_unit(unit_text, "");
    return true;
  } catch (const InputError&) {
    return false;
  }
}

Table parse_lines(io::LineReader& reader, const std::string& source, const ColumnNames& columns) {
  Table table;
  table.source = source;
  std::vector<TableColumn> raw;  // in file order, sigma columns included
  // With a column mapping, the export's other fields that are not NAME[UNIT] with a known unit
  // are left unread.
  std::vector<bool> unread;
  bool header_seen = false;
  Dialect dialect;
  auto at = [&](int line, int column) {
    return source + ":" + std::to_string(line) + ":" + std::to_string(column);
  };
  // Metadata numbers above the header wait for it: it tells whether "0,3" is a decimal comma.
  struct PendingNumber {
    std::string key, value, where;
    Unit unit;
    int line = 0;
  };
  std::vector<PendingNumber> pending;
  std::map<std::string, PendingNumber> first_number;  // each key's first line, for a repeat
  auto set_number = [&](const PendingNumber& entry) {
    double number = 0.0;
    if (!parse_cell(entry.value, dialect, number))
      throw InputError(not_a_number(entry.where + ": metadata " + entry.key, entry.value, dialect));
    const double si = to_si(number, entry.unit);
    // Two values for one quantity: the fit would take one of them without a word. The same value
    // in two units (9 um, 9000 nm) may differ in its last bits after conversion.
    const auto [first, added] = first_number.emplace(entry.key, entry);
    const double before = added ? si : table.metadata_si.at(entry.key);
    if (!(std::abs(si - before) <= 1e-12 * std::abs(before)))
      throw InputError(at(entry.line, 1) + ": metadata " + entry.key + " is given again, as " +
                       entry.value + unit_suffix(entry.unit.text) + " (line " +
                       std::to_string(first->second.line) + ": " + first->second.value +
                       unit_suffix(first->second.unit.text) + "): expected one value");
    table.metadata_si[entry.key] = si;
    table.metadata_unit[entry.key] = entry.unit;
  };
  while (char* text = reader.next_line()) {
    const int line = static_cast<int>(reader.get_file_line());
    const std::string content = trim(text);
    if (content.empty()) continue;
    if (content.front() == '#') {
      const std::string body = trim(std::string_view(content).substr(1));
      const auto colon = body.find(':');
      if (colon == std::string::npos) continue;  // a plain comment
      const std::string key_field = trim(std::string_view(body).substr(0, colon));
      const std::string value = trim(std::string_view(body).substr(colon + 1));
      if (key_field.find('[') != std::string::npos) {
        const auto [key, unit_text] = split_name_unit(key_field, at(line, 1));
        PendingNumber entry{key, value, at(line, static_cast<int>(content.find(':')) + 2),
                            parse_unit(unit_text, at(line, 1) + ": metadata " + key), line};
        if (header_seen)
          set_number(entry);
        else
          pending.push_back(std::move(entry));
        table.metadata[key] = value;
        table.metadata_line[key] = line;
      } else {
        table.metadata[key_field] = value;
        table.metadata_line[key_field] = line;
      }
      continue;
    }
    if (!header_seen) dialect = dialect_of(content);
    const std::vector<std::string> fields =
        split_fields(content, dialect.separator, [&](int column) { return at(line, column); });
    if (!header_seen) {
      header_seen = true;
      for (const auto& entry : pending) set_number(entry);
      for (const auto& [field, meaning] : columns)
        if (std::find(fields.begin(), fields.end(), field) == fields.end()) {
          std::string present;
          for (const auto& f : fields) present += (present.empty() ? "\"" : ", \"") + f + "\"";
          throw InputError(at(line, 1) + ": the column \"" + field + "\" given for " + meaning +
                           " is not in the header, which has " + present);
        }
      for (std::size_t k = 0; k < fields.size(); ++k) {
        const int column = static_cast<int>(k) + 1;
        const auto mapped = columns.find(fields[k]);
        unread.push_back(!columns.empty() && mapped == columns.end() &&
                         !is_column_header(fields[k]));
        if (unread.back()) {
          raw.emplace_back();
          continue;
        }
        auto [name, unit_text] = split_name_unit(
            mapped == columns.end() ? fields[k] : mapped->second, at(line, column));
        for (const auto& previous : raw)
          if (previous.name == name)
            throw InputError(at(line, column) + ": column \"" + name + "\" appears twice (also column " +
                             std::to_string(previous.file_column) + ")");
        TableColumn c;
        c.name = name;
        c.unit = parse_unit(unit_text, at(line, column) + ": column " + name);
        c.file_column = column;
        raw.push_back(std::move(c));
      }
      continue;
    }
    if (fields.size() != raw.size())
      throw InputError(at(line, static_cast<int>(std::min(fields.size(), raw.size())) + 1) +
                       ": expected " + std::to_string(raw.size()) + " values as in the header, found " +
                       std::to_string(fields.size()));
    for (std::size_t k = 0; k < fields.size(); ++k) {
      if (unread[k]) continue;
      double number = 0.0;
      if (!parse_cell(fields[k], dialect, number))
        throw InputError(not_a_number(at(line, static_cast<int>(k) + 1) + ": " + raw[k].name,
                                      fields[k], dialect));
      raw[k].values.push_back(to_si(number, raw[k].unit));
    }
    table.row_lines.push_back(line);
  }
  if (!header_seen) throw InputError(source + ":1:1: empty file: expected a header NAME[UNIT],...");
  if (table.row_lines.empty())
    throw InputError(source + ": no data rows below the header");
  // Attach NAME_sigma columns to NAME.
  for (auto& c : raw) {
    const bool is_sigma = c.name.size() > 6 && c.name.ends_with("_sigma");
    if (!is_sigma && !c.name.empty()) table.columns.push_back(c);  // unnamed: left unread
  }
  for (const auto& c : raw) {
    if (!(c.name.size() > 6 && c.name.ends_with("_sigma"))) continue;
    const std::string base = c.name.substr(0, c.name.size() - 6);
    auto target = std::find_if(table.columns.begin(), table.columns.end(),
                               [&](const TableColumn& t) { return t.name == base; });
    const int header_line = table.row_lines.front() - 1;
    if (target == table.columns.end())
      throw InputError(source + ":" + std::to_string(header_line) + ":" + std::to_string(c.file_column) +
                       ": " + c.name + " has no column " + base + " to belong to");
    if (!same_dimension(c.unit, target->unit))
      throw InputError(source + ":" + std::to_string(header_line) + ":" + std::to_string(c.file_column) +
                       ": " + c.name + " [" + c.unit.text + "] must have the dimension of " + base +
                       " [" + target->unit.text + "]");
    for (std::size_t row = 0; row < c.values.size(); ++row)
      if (!(c.values[row] > 0.0))
        throw InputError(source + ":" + std::to_string(table.row_lines[row]) + ":" +
                         std::to_string(c.file_column) + ": " + c.name +
                         ": expected a standard deviation > 0, found " + detail::format_number(c.values[row] / c.unit.factor));
    target->sigma = c.values;
  }
  return table;
}

}  // namespace

void add_column_name(ColumnNames& columns, const std::string& meaning, const std::string& field,
                     const std::string& where) {
  const std::string at = where + " \"" + field + "\"";
  const auto [name, unit_text] = split_name_unit(meaning, at);
  parse_unit(unit_text, at + ": column " + name);
  const auto [previous, added] = columns.emplace(field, meaning);
  if (!added)
    throw InputError(at + ": given for both " + previous->second + " and " + meaning +
                     ": expected one NAME[UNIT] per header field");
}

const TableColumn* Table::find(const std::string& name) const {
  for (const auto& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

const TableColumn& Table::require(const std::string& name, const std::string& si_unit) const {
  const TableColumn* c = find(name);
  const int header_line = row_lines.empty() ? 1 : row_lines.front() - 1;
  if (!c) {
    std::string present;
    for (const auto& other : columns) present += (present.empty() ? "" : ", ") + other.name;
    throw InputError(source + ":" + std::to_string(header_line) + ":1: missing column " + name +
                     " (a quantity in " + si_unit + " or a prefixed unit of it, e.g. " + name + "[" +
                     si_unit + "]); the header has " + present);
  }
  if (!same_dimension(c->unit, parse_unit(si_unit)))
    throw InputError(source + ":" + std::to_string(header_line) + ":" + std::to_string(c->file_column) +
                     ": column " + name + " [" + c->unit.text + "] must have the dimension of " + si_unit);
  return *c;
}

double Table::metadata_number(const std::string& key, const std::string& si_unit,
                              std::optional<double> fallback) const {
  const auto it = metadata_si.find(key);
  if (it == metadata_si.end()) {
    const auto written = metadata_line.find(key);
    // "# radius: 9" is a comment to the reader, but a number of unknown unit to the fit.
    if (written != metadata_line.end())
      throw InputError(source + ":" + std::to_string(written->second) + ":1: metadata " + key +
                       " has no unit: expected \"# " + key + "[UNIT]: VALUE\" with " + si_unit +
                       " or a prefixed unit");
    if (fallback) return *fallback;
    throw InputError(source + ": missing metadata line \"# " + key + "[UNIT]: VALUE\" (" + si_unit +
                     " or a prefixed unit)");
  }
  // A radius in GPa would otherwise be taken as 9e9 m without a word.
  const Unit& unit = metadata_unit.at(key);
  if (!same_dimension(unit, parse_unit(si_unit)))
    throw InputError(source + ":" + std::to_string(metadata_line.at(key)) + ":1: metadata " + key +
                     " [" + unit.text + "] must have the dimension of " + si_unit);
  return it->second;
}

std::string Table::where(const TableColumn& column, std::size_t row) const {
  return source + ":" + std::to_string(row_lines.at(row)) + ":" + std::to_string(column.file_column);
}

Table read_table(const std::string& path, const ColumnNames& columns) {
  std::error_code status;
  if (!std::filesystem::is_regular_file(path, status))
    throw InputError(path + ": " + (status ? "cannot be opened (" + status.message() + ")" : "no such file"));
  try {
    io::LineReader reader(path);
    return parse_lines(reader, path, columns);
  } catch (const io::error::base& error) {
    throw InputError(path + ": " + error.what());
  }
}

Table parse_table(const std::string& text, const std::string& source, const ColumnNames& columns) {
  try {
    io::LineReader reader(source, text.data(), text.data() + text.size());
    return parse_lines(reader, source, columns);
  } catch (const io::error::base& error) {
    throw InputError(source + ": " + error.what());
  }
}

}  // namespace contactcal
