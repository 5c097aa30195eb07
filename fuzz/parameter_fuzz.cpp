// libFuzzer target: the JSON parameter-file reader and the building of its contact model.
#include <cstdint>
#include <string>

#include "contactcal/contact/error.h"
#include "contactcal/data/parameter_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto parameters = contactcal::build_parameter_set(
        contactcal::parse_parameter_json(text, "fuzz.json"));
    (void)parameters.particle_wall();
    (void)parameters.particle_particle();
  } catch (const contactcal::InputError&) {
  }
  return 0;
}
