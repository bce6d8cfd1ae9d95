#include "io/map_h5.hpp"

#include "io/h5file.hpp"
#include "io/map_scales.hpp"

#include <algorithm>
#include <cstdio>

namespace vs {

namespace {

constexpr const char* kMapSchema = "vibrosweep-map-1";
constexpr const char* kMapJobSchema = "vibrosweep-map-job-1";
constexpr const char* kMapPartSchema = "vibrosweep-map-part-1";

// The cell datasets: stored [ny][nx]; in a part, the row segment.
constexpr const char* kIntCells[] = {"/period", "/impacts_per_cycle", "/label_code"};
constexpr const char* kDoubleCells[] = {"/lyapunov_max", "/floquet_max", "/impulse_max"};

// Parses "row-<r>-cols-<first>-<last>.h5".
bool parse_name(const std::string& name, int& row, ColumnRange& c) {
  long long r = 0, a = 0, b = 0;
  int used = 0;
  if (std::sscanf(name.c_str(), "row-%lld-cols-%lld-%lld.h5%n", &r, &a, &b, &used) != 3 ||
      used != static_cast<int>(name.size()))
    return false;
  row = static_cast<int>(r);
  c = {a, b};
  return r >= 0 && a >= 0 && b > a;
}

std::string part_name(int row, const ColumnRange& c) {
  return "row-" + std::to_string(row) + "-cols-" + std::to_string(c.first) + "-" + std::to_string(c.last) + ".h5";
}

} // namespace

MapCells map_cells(const PartResult& p) {
  const int64_t n = p.columns.width();
  MapCells c;
  c.period.resize(n), c.impacts_per_cycle.resize(n), c.label_code.resize(n);
  c.lyapunov_max.resize(n), c.floquet_max.resize(n), c.impulse_max.assign(n, 0);
  for (int64_t j = 0; j < n; ++j) {
    const LaneAnalysis& a = p.analysis[j];
    c.period[j] = a.period, c.impacts_per_cycle[j] = a.impacts_per_cycle, c.label_code[j] = a.label_code;
    c.lyapunov_max[j] = a.lyapunov, c.floquet_max[j] = a.floquet_max;
    for (int64_t i = p.lanes.offsets[j]; i < p.lanes.offsets[j + 1]; ++i)
      c.impulse_max[j] = std::max(c.impulse_max[j], p.lanes.impacts[i].impulse_star);
  }
  return c;
}

void write_map_part(const std::string& out, int row, const PartResult& p, const std::string& identity) {
  H5Writer w(parts_dir_of(out) + "/" + part_name(row, p.columns));
  const MapCells c = map_cells(p);
  const std::vector<int32_t>* ints[] = {&c.period, &c.impacts_per_cycle, &c.label_code};
  const std::vector<double>* doubles[] = {&c.lyapunov_max, &c.floquet_max, &c.impulse_max};
  for (int k = 0; k < 3; ++k) w.write_vector(kIntCells[k], std::span<const int32_t>(*ints[k]));
  for (int k = 0; k < 3; ++k) w.write_vector(kDoubleCells[k], std::span<const double>(*doubles[k]));
  w.set_int_attr("/", "row", row);
  w.set_int_attr("/", "columns_first", p.columns.first);
  w.set_int_attr("/", "columns_last", p.columns.last);
  w.set_int_attr("/", "modes_propagated", p.lanes.modes_propagated);
  w.set_string_attr("/", "identity", identity);
  w.set_provenance(kMapPartSchema);
  w.commit();
}

/// Row r's finished parts, kept as part files.
class MapPartsDir::RowStore : public PartStore {
public:
  RowStore(MapPartsDir& owner, int row) : owner_(owner), row_(row) {}
  std::vector<ColumnRange> finished() const override { return done; }
  void put(const PartResult& p) override {
    write_map_part(owner_.out_, row_, p, owner_.info_.identity);
    done.push_back(p.columns);
  }
  std::vector<LaneStart> carry(int64_t, bool) const override {
    throw IoError(owner_.dir_.path() + ": a map has no continuation");
  }
  std::vector<ColumnRange> done;

private:
  MapPartsDir& owner_;
  int row_;
};

MapPartsDir::MapPartsDir(const std::string& out, const MapRunInfo& info, bool resume)
    : dir_(out, info.identity, kMapJobSchema, resume), out_(out), info_(info) {
  for (size_t r = 0; r < info.y.size(); ++r) rows_.push_back(std::make_unique<RowStore>(*this, static_cast<int>(r)));
  if (!resume) {
    try {
      H5Writer w(dir_.job_file());
      w.write_vector("/x", std::span<const double>(info.x));
      w.write_vector("/y", std::span<const double>(info.y));
      w.set_string_attr("/", "identity", info.identity);
      w.set_provenance(kMapJobSchema);
      w.commit();
    } catch (...) { // a fresh directory without its job file (a full disk) holds nothing to resume
      dir_.remove();
      throw;
    }
  }
  scan();
}

void MapPartsDir::scan() {
  for (auto& row : rows_) row->done.clear();
  int r = 0;
  ColumnRange c;
  for (const std::string& name : dir_.finished_files())
    if (parse_name(name, r, c) && r < static_cast<int>(rows_.size())) rows_[r]->done.push_back(c);
}

MapPartsDir::~MapPartsDir() = default;

PartStore& MapPartsDir::row(int r) {
  return *rows_.at(r);
}

bool MapPartsDir::merge_into(const std::string& out,
                             const std::vector<std::pair<std::string, std::string>>& provenance) {
  scan();
  const size_t nx = info_.x.size(), ny = info_.y.size();
  H5Writer w(out);
  w.write_vector("/x", std::span<const double>(info_.x));
  w.write_vector("/y", std::span<const double>(info_.y));
  for (const char* name : kIntCells) w.create_matrix<int32_t>(name, ny, nx, name == kIntCells[2] ? kLabelFailed : 0);
  for (const char* name : kDoubleCells) w.create_matrix<double>(name, ny, nx, 0.0);
  std::vector<int32_t> modes_propagated(ny, 0);
  int64_t rows_done = 0, cells = 0;
  for (size_t r = 0; r < ny; ++r) {
    int64_t row_cells = 0;
    for (const ColumnRange& c : rows_[r]->done) {
      const H5Reader f(dir_.file(part_name(static_cast<int>(r), c)));
      if (f.read_string_attr("/", "identity") != info_.identity)
        throw IoError(f.path() + ": made by another run than " + dir_.job_file());
      for (const char* name : kIntCells)
        w.write_row_slab<int32_t>(name, r, c.first, std::span<const int32_t>(f.read_vector<int32_t>(name, c.width())));
      for (const char* name : kDoubleCells)
        w.write_row_slab<double>(name, r, c.first, std::span<const double>(f.read_vector<double>(name, c.width())));
      modes_propagated[r] =
          std::max<int32_t>(modes_propagated[r], static_cast<int32_t>(f.read_int_attr("/", "modes_propagated")));
      row_cells += c.width();
    }
    cells += row_cells;
    rows_done += row_cells == static_cast<int64_t>(nx);
  }
  w.write_vector("/modes_propagated", std::span<const int32_t>(modes_propagated));
  w.set_string_attr("/", "x_key", "omega_star");
  w.set_string_attr("/", "y_key", info_.y_key);
  w.set_int_attr("/", "rows_done", rows_done);
  w.set_int_attr("/", "cells_done", cells);
  w.set_int_attr("/", "transient", info_.transient);
  w.set_int_attr("/", "record", info_.record);
  w.set_int_attr("/", "analysis_pmax", info_.pmax);
  w.set_string_attr("/", "params_toml", info_.params_toml);
  w.set_string_attr("/", "identity", info_.identity);
  for (const auto& [k, v] : provenance) w.set_string_attr("/provenance", k, v);
  annotate_map_scales(w, info_.y_key);
  w.set_provenance(kMapSchema);
  const bool complete = cells == static_cast<int64_t>(nx * ny);
  if (complete)
    w.commit();
  else
    w.commit_incomplete();
  return complete;
}

} // namespace vs
