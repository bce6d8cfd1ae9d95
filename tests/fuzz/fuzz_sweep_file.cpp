// libFuzzer target: the sweep-file readers of `merge` and `--resume` (schema, columns, finished lanes, the merge
// itself into a scratch output), on any bytes written to a file.
#include "fuzz_input.hpp"
#include "io/h5file.hpp"
#include "io/sweep_h5.hpp"

#include <new>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const vs::fuzz::InputFile file(data, size, ".h5");
  const std::string out = file.path() + ".merged.h5";
  try {
    vs::MergeOptions mo;
    {
      const vs::H5Reader f(file.path());
      if (!f.has_attr("/", "schema") || f.read_string_attr("/", "schema") != "vibrosweep-sweep-1") return 0;
      mo.columns = vs::sweep_file_columns(f);
      vs::finished_columns(f);
    }
    mo.allow_gaps = true;
    mo.compress = 0;
    vs::merge_sweep_files(file.path(), {{file.path(), {}}}, out, mo);
  } catch (const vs::IoError&) {
  } catch (const std::bad_alloc&) { // a declared size beyond memory: main makes it "out of memory", exit 1
  }
  std::remove(out.c_str());
  return 0;
}
