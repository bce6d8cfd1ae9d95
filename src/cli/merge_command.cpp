// `vibrosweep merge`: joins the slices of one sweep (--lanes runs) into one file, or snapshots a run in progress.
#include "cli/commands.hpp"
#include "cli/param_options.hpp"
#include "cli/provenance.hpp"
#include "io/h5file.hpp"
#include "io/output_claim.hpp"
#include "io/sweep_h5.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace vs::cli {

namespace fs = std::filesystem;

Command add_merge_command(CLI::App& app) {
  struct MergeArgs {
    std::vector<std::string> inputs;
    std::string out;
    int compress = 1;
  };
  auto opt = std::make_shared<MergeArgs>();
  CLI::App* sub = app.add_subcommand(
      "merge", "join sweep slices (--lanes) into one file, or snapshot a run in progress from its OUT.parts directory");
  sub->add_option("inputs", opt->inputs, "sweep files of one run's slices, or one OUT.parts directory")->required();
  sub->add_option("--out", opt->out, "output HDF5 file")->required();
  sub->add_option("--compress", opt->compress, "gzip level of the impact arrays, 0..9 (default 1)");
  return {sub, [opt]() {
            if (opt->compress < 0 || opt->compress > 9)
              throw UsageError("--compress = " + std::to_string(opt->compress) + ": must be in [0, 9]");
            check_writable(opt->out);
            std::error_code ec;
            for (const std::string& p : opt->inputs)
              if (fs::exists(p, ec) && fs::exists(opt->out, ec) && fs::equivalent(p, opt->out, ec))
                throw UsageError("merge: --out " + opt->out + " is one of the inputs");
            const OutputClaim claim(opt->out); // a second merge on the same --out is refused
            MergeOptions mo;
            mo.compress = opt->compress;
            std::string info;
            std::vector<MergeInput> inputs;
            if (opt->inputs.size() == 1 && fs::is_directory(opt->inputs[0], ec)) { // a run in progress: a snapshot
              const fs::path dir(opt->inputs[0]);
              info = (dir / "job.h5").string();
              if (!fs::exists(info, ec)) throw IoError(dir.string() + ": no job.h5: not a vibrosweep parts directory");
              for (const auto& e : fs::directory_iterator(dir, ec)) {
                const std::string name = e.path().filename().string();
                if (name.starts_with("cols-") && name.ends_with(".h5")) inputs.push_back({e.path().string(), {}});
              }
              const H5Reader job(info);
              mo.columns = {job.read_int_attr("/", "slice_first"), job.read_int_attr("/", "slice_last")};
              mo.allow_gaps = true;
            } else {
              int64_t first = INT64_MAX, last = 0;
              for (const std::string& p : opt->inputs) {
                inputs.push_back({p, {}});
                const H5Reader f(p);
                if (!f.has_attr("/", "schema") || f.read_string_attr("/", "schema") != "vibrosweep-sweep-1")
                  throw IoError(p + ": not a vibrosweep sweep file");
                const ColumnRange c = sweep_file_columns(f);
                if (c.first < first) first = c.first, info = p;
                last = std::max(last, c.last);
              }
              mo.columns = {first, last};
            }
            mo.provenance = provenance(0, false);
            mo.provenance.emplace_back("merged_from", [&] {
              std::string s;
              for (const std::string& p : opt->inputs) {
                if (!s.empty()) s += ' ';
                s += p;
              }
              return s;
            }());
            const MergeResult r = merge_sweep_files(info, inputs, opt->out, mo);
            std::fprintf(stderr, "%lld of %lld lanes, %lld impacts in %s%s\n", static_cast<long long>(r.lanes_done),
                         static_cast<long long>(r.lanes), static_cast<long long>(r.impacts), opt->out.c_str(),
                         r.complete ? "" : " (complete = 0)");
            return 0;
          }};
}

} // namespace vs::cli
