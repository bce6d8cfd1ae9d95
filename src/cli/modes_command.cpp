// `vibrosweep modes`: the modal precomputation, as a table, as JSON, or as the HDF5 modal-data file.
#include "cli/commands.hpp"
#include "cli/param_options.hpp"
#include "cli/terminal.hpp"
#include "io/h5file.hpp"
#include "io/modal_h5.hpp"
#include "io/modes_json.hpp"
#include "io/output_claim.hpp"
#include "model/excited_modes.hpp"
#include "model/modes.hpp"
#include "model/param_input.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

namespace vs::cli {

namespace {

struct ModesOptions {
  ParamOptions params;
  bool json = false;
  std::string out;
  int grid = 401;
};

// Per mode of state s: 1 when the excitation can reach it (model/excited_modes.hpp), 0 when a sweep leaves it out.
std::vector<int> excited_flags(const ModeSubset& keep, int s, int n) {
  std::vector<int> f(n, 0);
  for (int i : keep.keep[s]) f[i] = 1;
  return f;
}

const char* symmetry_label(Symmetry s) {
  return s == Symmetry::Symmetric ? "symmetric" : s == Symmetry::Antisymmetric ? "antisymmetric" : "";
}

void print_table(const ModeSet& ms) {
  const Params& p = ms.params;
  const ModeSubset keep = excited_modes(ms.modal());
  bool any_dropped = false;
  std::printf("omega_1 = %.6f rad/s (%.4f Hz)   k_b = %.6e N/m   L = %.6g m   k = %.6e N/m (k* = %.6g)\n", ms.omega1,
              ms.omega1 / (2 * std::numbers::pi), ms.k_b, p.total_length(), p.contact.k, p.contact.k / ms.k_b);
  for (int s = 0; s < 2; ++s) {
    const StateModes& st = ms.state[s];
    std::printf("\nstate S%d (%s)   orthonormality error %.2e\n", s, s == 0 ? "free" : "in contact",
                ms.orthonormality_error(s));
    std::printf("%5s %14s %14s %14s %14s  %s\n", "mode", "omega*", "Hz", "Gamma", "psi", "");
    const std::vector<int> f = excited_flags(keep, s, p.modes);
    for (size_t i = 0; i < st.omega.size(); ++i) {
      std::printf("%5zu %14.8f %14.6f %14.6e %14.6e  %s%s\n", i + 1, st.omega[i] / ms.omega1,
                  st.omega[i] / (2 * std::numbers::pi), st.gamma[i], st.psi[i], symmetry_label(st.symmetry[i]),
                  f[i] ? "" : "  unexcited");
      any_dropped |= !f[i];
    }
  }
  if (any_dropped)
    std::printf("\nunexcited: Gamma = psi = 0 and no T01 coupling to an excited mode; sweep leaves these modes out "
                "(--all-modes keeps them)\n");
}

} // namespace

Command add_modes_command(CLI::App& app) {
  auto opt = std::make_shared<ModesOptions>();
  CLI::App* sub = app.add_subcommand("modes", "natural frequencies and modes of both contact states");
  opt->params.add_to(*sub);
  sub->add_flag("--json", opt->json, "print one JSON object instead of the table");
  sub->add_option("--out", opt->out, "write the modal data (HDF5, docs/modal-schema.md)");
  sub->add_option("--grid", opt->grid, "mode-shape samples over [0, L] in --out")->check(CLI::Range(2, 1000000));
  return {sub, [opt]() {
            const Params p = opt->params.load();
            if (!opt->out.empty()) check_writable(opt->out);
            if (!opt->out.empty()) check_output_is_no_input(opt->out, {{"--config", opt->params.config}});
            std::optional<OutputClaim> claim; // a second run on the same --out is refused
            if (!opt->out.empty()) claim.emplace(opt->out);
            const ModeSet ms = solve_modes(p);
            if (stop_requested().load()) return 128 + stop_signal(); // nothing printed or written
            if (opt->json)
              std::printf("%s\n", modes_json(ms).c_str());
            else
              print_table(ms);
            if (!opt->out.empty()) write_modal_h5(opt->out, ms, opt->grid, to_toml(p));
            return 0;
          }};
}

} // namespace vs::cli
