// libFuzzer target: the CSV table reader (units, sigma columns, metadata). Any input must give a
// Table or an InputError; anything else (a crash, another exception, a sanitizer report) is a bug.
#include <cstdint>
#include <string>

#include "contactcal/contact/error.h"
#include "contactcal/data/table.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)contactcal::parse_table(text, "fuzz.csv");
  } catch (const contactcal::InputError&) {
  }
  return 0;
}
