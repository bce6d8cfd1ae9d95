// libFuzzer target: the modal-file reader (sweep/trace/map --modal), on any bytes written to a file.
#include "fuzz_input.hpp"
#include "io/h5file.hpp"
#include "io/modal_h5.hpp"

#include <new>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const vs::fuzz::InputFile file(data, size, ".h5");
  try {
    vs::read_modal_h5(file.path());
  } catch (const vs::IoError&) {
  } catch (const std::bad_alloc&) { // a declared size beyond memory: main makes it "out of memory", exit 1
  }
  return 0;
}
