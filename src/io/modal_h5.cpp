// Writing and validated reading of the modal file (schema vibrosweep-modal-1, docs/modal-schema.md).
#include "io/modal_h5.hpp"

#include "io/h5file.hpp"
#include "model/params.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace vs {

namespace {

// Relative tolerance of the schema's redundancy checks (omega_star, omega1_rad_s, the ends of x).
constexpr double kRelTol = 1e-9;

// Limits of a modal file read: its size (100 modes on vibrosweep's grid take 0.75 MB) and the points of its grid /x,
// checked before anything is read (a small compressed dataset may declare any shape).
constexpr std::uintmax_t kMaxModalBytes = std::uintmax_t{64} << 20;
constexpr std::size_t kMaxGridPoints = 100000;

// The group of contact state s: "/state0" or "/state1".
std::string state_group(int s) {
  return "/state" + std::to_string(s);
}

// A number for an error message.
std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// Checks of one modal file, each failure an IoError naming the file and the object.
class Validator {
public:
  explicit Validator(const H5Reader& r) : r_(r) {}

  IoError error(const std::string& object, const std::string& what) const {
    return IoError(r_.path() + ": " + object + ": " + what);
  }

  double finite_attr(const std::string& name) const {
    const double v = r_.read_double_attr("/", name);
    if (!std::isfinite(v)) throw error("/", "attribute '" + name + "' is not finite");
    return v;
  }

  double positive_attr(const std::string& name) const {
    const double v = finite_attr(name);
    if (!(v > 0)) throw error("/", "attribute '" + name + "' = " + num(v) + " must be > 0");
    return v;
  }

  double non_negative_attr(const std::string& name) const {
    const double v = finite_attr(name);
    if (!(v >= 0)) throw error("/", "attribute '" + name + "' = " + num(v) + " must be >= 0");
    return v;
  }

  void finite(const std::string& object, const std::vector<double>& v) const {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i])) throw error(object, "value " + std::to_string(i) + " is not finite");
  }

  std::vector<double> finite_vector(const std::string& object, std::size_t n) const {
    std::vector<double> v = r_.read_vector<double>(object, n);
    finite(object, v);
    return v;
  }

  // Frequencies: finite, > 0, ascending.
  std::vector<double> frequencies(const std::string& object, std::size_t n) const {
    std::vector<double> w = finite_vector(object, n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!(w[i] > 0)) throw error(object, "value " + std::to_string(i) + " = " + num(w[i]) + " must be > 0");
      if (i > 0 && w[i] < w[i - 1])
        throw error(object,
                    "not ascending at value " + std::to_string(i) + " (" + num(w[i - 1]) + " then " + num(w[i]) + ")");
    }
    return w;
  }

  // The sampling grid: at least two finite points, strictly ascending, within [0, L].
  std::size_t grid(double L) const {
    const std::vector<std::size_t> shape = r_.shape("/x");
    if (shape.size() == 1 && shape[0] > kMaxGridPoints)
      throw error("/x", "has " + std::to_string(shape[0]) + " points, more than the limit of " +
                            std::to_string(kMaxGridPoints));
    const std::vector<double> x = r_.read_vector<double>("/x");
    finite("/x", x);
    if (x.size() < 2) throw error("/x", "has " + std::to_string(x.size()) + " points, expected at least 2");
    for (std::size_t i = 1; i < x.size(); ++i)
      if (!(x[i] > x[i - 1])) throw error("/x", "not strictly ascending at value " + std::to_string(i));
    if (x.front() < -kRelTol * L || x.back() > L * (1 + kRelTol))
      throw error("/x", "spans [" + num(x.front()) + ", " + num(x.back()) + "], outside [0, L = " + num(L) + "]");
    return x.size();
  }

  // One state's modal data; also checks omega_star against omega_rad_s / omega1 and the shapes' grid.
  StateModal state(int s, std::size_t n, double omega1, std::size_t g) const {
    const std::string grp = state_group(s);
    StateModal st;
    st.omega = frequencies(grp + "/omega_rad_s", n);
    const std::vector<double> star = finite_vector(grp + "/omega_star", n);
    for (std::size_t i = 0; i < n; ++i)
      if (std::abs(star[i] - st.omega[i] / omega1) > kRelTol * st.omega[i] / omega1)
        throw error(grp + "/omega_star",
                    "value " + std::to_string(i) + " = " + num(star[i]) +
                        " disagrees with omega_rad_s / omega1_rad_s = " + num(st.omega[i] / omega1));
    st.gamma = finite_vector(grp + "/gamma", n);
    st.psi = finite_vector(grp + "/psi", n);
    st.Y = finite_vector(grp + "/Y", n);
    st.Theta = finite_vector(grp + "/Theta", n);
    finite(grp + "/shapes", r_.read_matrix<double>(grp + "/shapes", n, g).data);
    return st;
  }

private:
  const H5Reader& r_;
};

// Dimensions, coordinates and CF attributes of a modal file (docs/modal-schema.md, "Reading with xarray"): the
// grid /x, one mode dimension per state (/mode_state0, /mode_state1) and T01 over (S1 mode, S0 mode).
void annotate_modal(H5Writer& w, std::size_t modes) {
  w.make_dimension_scale("/x", "x");
  w.set_cf_attrs("/x", "m", "global x of the shape samples");
  struct Var {
    const char *name, *units, *long_name;
  };
  const Var per_mode[] = {
      {"omega_rad_s", "rad/s", "natural frequencies"},
      {"omega_star", "1", "natural frequencies omega_i / omega_1"},
      {"gamma", "kg^0.5", "participation factors Gamma_i"},
      {"psi", "kg^-0.5", "contact influences psi_i = Y_i + d Theta_i"},
      {"Y", "kg^-0.5", "centroid displacement of each mode"},
      {"Theta", "kg^-0.5 m^-1", "body rotation of each mode"},
      {"shapes", "kg^-0.5", "mode shapes phi_i(x)"},
  };
  for (int s = 0; s < 2; ++s) {
    const std::string grp = state_group(s), dim = "/mode_state" + std::to_string(s);
    w.make_dimension(dim, modes);
    for (const Var& v : per_mode) {
      const std::string path = grp + "/" + v.name;
      w.attach_dimension_scale(path, dim, 0);
      w.set_cf_attrs(path, v.units, std::string(v.long_name) + " of state S" + std::to_string(s));
    }
    w.attach_dimension_scale(grp + "/shapes", "/x", 1);
  }
  w.attach_dimension_scale("/T01", "/mode_state1", 0);
  w.attach_dimension_scale("/T01", "/mode_state0", 1);
  w.set_cf_attrs("/T01", "1", "state projection T01(p, q) = <M phi_q^(0), phi_p^(1)>");
}

} // namespace

SampledShapes sample_shapes(const ModeSet& ms, int grid_points) {
  if (grid_points < 2)
    throw std::invalid_argument("write_modal_h5: grid_points = " + std::to_string(grid_points) + " must be at least 2");
  const auto g = static_cast<std::size_t>(grid_points);
  const double L = ms.params.total_length();
  SampledShapes out;
  out.x.resize(g);
  for (std::size_t j = 0; j < g; ++j) out.x[j] = L * static_cast<double>(j) / static_cast<double>(g - 1);
  out.x.back() = L;
  for (int s = 0; s < 2; ++s) {
    const auto n = static_cast<std::size_t>(ms.state[s].omega.size());
    out.shapes[s].resize(n * g);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < g; ++j) out.shapes[s][i * g + j] = ms.displacement(s, static_cast<int>(i), out.x[j]);
  }
  return out;
}

void write_modal_h5(const std::string& path, const ModeSet& ms, int grid_points, const std::string& params_toml) {
  if (grid_points < 2)
    throw std::invalid_argument("write_modal_h5: grid_points = " + std::to_string(grid_points) + " must be at least 2");
  const ModalModel m = ms.modal();
  const auto n = static_cast<std::size_t>(m.modes);
  const auto g = static_cast<std::size_t>(grid_points);

  H5Writer w(path);
  w.set_provenance(kModalSchema);
  w.set_double_attr("/", "omega1_rad_s", m.omega1);
  w.set_double_attr("/", "k_b", m.k_b);
  w.set_double_attr("/", "L", m.L);
  w.set_int_attr("/", "modes", m.modes);
  w.set_double_attr("/", "contact_k", m.k);
  w.set_double_attr("/", "contact_c", m.c);
  w.set_double_attr("/", "contact_d", ms.params.contact_offset());
  w.set_string_attr("/", "params_toml", params_toml);

  const SampledShapes sampled = sample_shapes(ms, grid_points);
  w.write_vector("/x", sampled.x);

  for (int s = 0; s < 2; ++s) {
    const std::string grp = state_group(s);
    const StateModal& st = m.state[s];
    std::vector<double> star(n);
    for (std::size_t i = 0; i < n; ++i) star[i] = st.omega[i] / m.omega1;
    w.write_vector(grp + "/omega_rad_s", st.omega);
    w.write_vector(grp + "/omega_star", star);
    w.write_vector(grp + "/gamma", st.gamma);
    w.write_vector(grp + "/psi", st.psi);
    w.write_vector(grp + "/Y", st.Y);
    w.write_vector(grp + "/Theta", st.Theta);
    w.write_matrix(grp + "/shapes", sampled.shapes[s], n, g);
  }

  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> t01 = m.T01;
  w.write_matrix("/T01", std::span<const double>(t01.data(), static_cast<std::size_t>(t01.size())),
                 static_cast<std::size_t>(t01.rows()), static_cast<std::size_t>(t01.cols()));
  annotate_modal(w, n);
  w.commit();
}

ModalModel read_modal_h5(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxModalBytes)
    throw IoError(path + ": " + std::to_string(bytes) + " bytes, more than the limit of 64 MiB for a modal file");
  const H5Reader r(path);
  const Validator v(r);
  const std::string schema = r.read_string_attr("/", "schema");
  if (schema != kModalSchema)
    throw v.error("/", "attribute 'schema' is '" + schema + "', expected '" + kModalSchema + "'");

  ModalModel m;
  const std::int64_t modes = r.read_int_attr("/", "modes");
  if (modes < 1 || modes > kMaxModes) // the kernel's per-lane arrays hold kMaxModes modes per state
    throw v.error("/", "attribute 'modes' = " + std::to_string(modes) + " must be in [1, " + std::to_string(kMaxModes) +
                           "] (the most modes per state the kernel holds)");
  m.modes = static_cast<int>(modes);
  m.omega1 = v.positive_attr("omega1_rad_s");
  m.k_b = v.positive_attr("k_b");
  m.L = v.positive_attr("L");
  m.k = v.non_negative_attr("contact_k"); // as contact.k: 0 is a stop without stiffness
  m.c = v.finite_attr("contact_c");
  v.finite_attr("contact_d");

  const auto n = static_cast<std::size_t>(modes);
  const std::size_t g = v.grid(m.L);
  for (int s = 0; s < 2; ++s) m.state[s] = v.state(s, n, m.omega1, g);
  if (std::abs(m.state[0].omega[0] - m.omega1) > kRelTol * m.omega1)
    throw v.error("/", "attribute 'omega1_rad_s' = " + num(m.omega1) +
                           " disagrees with /state0/omega_rad_s[0] = " + num(m.state[0].omega[0]));

  const Array2<double> t01 = r.read_matrix<double>("/T01", n, n);
  v.finite("/T01", t01.data);
  m.T01 = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      t01.data.data(), static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  return m;
}

} // namespace vs
