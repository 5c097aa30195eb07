// Parsing a JSON document (parameter files, campaigns) into nlohmann::json, with every failure of
// the parser - a syntax error, a number beyond the range of double - as one InputError naming the
// source, line and column.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace contactcal {

nlohmann::json parse_json_document(const std::string& text, const std::string& source);

}  // namespace contactcal
