// libFuzzer target: the TOML config reader (load_params with --config), on any bytes as the file.
#include "fuzz_input.hpp"
#include "model/param_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const vs::fuzz::InputFile file(data, size, ".toml");
  try {
    vs::load_params("", file.path(), {});
  } catch (const vs::ParamError&) { // the one failure it may report
  }
  return 0;
}
