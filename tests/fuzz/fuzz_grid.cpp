// libFuzzer target: the grid MIN:MAX:COUNT and list a,b,c parsers of --omega, --omega-list, --chain and map's axes.
#include "fuzz_input.hpp"
#include "sweep/sweep.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string in = vs::fuzz::text(data, size);
  try {
    vs::parse_omega_grid(in, "--omega", 1e5); // a smaller COUNT limit than the CLI's, to keep each run fast
  } catch (const std::invalid_argument&) {}
  try {
    vs::parse_number_list(in, "--omega-list");
  } catch (const std::invalid_argument&) {}
  return 0;
}
