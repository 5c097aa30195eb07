// Out of line: inlined into the contact model's file, this function drew a false -Wrestrict
// from GCC 12 inside std::string (the -O3 false positive of GCC bug 105329).
#include "contactcal/contact/parameters.h"

namespace contactcal {

std::string Range::describe() const {
  using detail::format_number;
  const bool has_lower = std::isfinite(lower);
  const bool has_upper = std::isfinite(upper);
  // Built from its first piece and appended to: both `string&& + string&&` and assigning a
  // literal to an empty string draw the false positive.
  if (has_lower && has_upper) {
    std::string out(lower_inclusive ? "[" : "(");
    out.append(format_number(lower)).append(", ").append(format_number(upper));
    out.append(upper_inclusive ? "]" : ")");
    return out;
  }
  if (has_lower) return std::string(lower_inclusive ? ">= " : "> ").append(format_number(lower));
  if (has_upper) return std::string(upper_inclusive ? "<= " : "< ").append(format_number(upper));
  return "any finite number";
}

}  // namespace contactcal
