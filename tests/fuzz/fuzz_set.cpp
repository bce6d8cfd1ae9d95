// libFuzzer target: `--set section.key=value` overrides (one per line of the input) through load_params.
#include "fuzz_input.hpp"
#include "model/param_input.hpp"

#include <algorithm>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string in = vs::fuzz::text(data, size);
  std::vector<std::string> sets;
  for (size_t at = 0; at <= in.size();) {
    const size_t end = std::min(in.find('\n', at), in.size());
    sets.push_back(in.substr(at, end - at));
    at = end + 1;
  }
  try {
    vs::load_params("", "", sets);
  } catch (const vs::ParamError&) {}
  return 0;
}
