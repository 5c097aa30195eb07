// libFuzzer target: the campaign reader (its JSON and the settings of each fit).
#include <cstdint>
#include <string>

#include "contactcal/contact/error.h"
#include "contactcal/fit/campaign.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)contactcal::parse_campaign(text, "fuzz/campaign.json");
  } catch (const contactcal::InputError&) {
  }
  return 0;
}
