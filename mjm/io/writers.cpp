#include "mjm/io/writers.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace mjm {

namespace {
const char* kBodyQuantities[] = {"x",  "y",  "z",  "qw",     "qx",     "qy",    "qz", "rx",
                                 "ry", "rz", "vx", "vy",     "vz",     "wx",    "wy", "wz",
                                 "ax", "ay", "az", "alphax", "alphay", "alphaz"};
const char* kCategories[] = {"tissue", "damping", "contact", "load"};
}  // namespace

std::vector<std::string> BodyColumns(const Model& model) {
  std::vector<std::string> c = {"t"};
  for (const Body& b : model.bodies) {
    for (const char* q : kBodyQuantities) c.push_back(b.name + "." + q);
    if (model.settings.output_wrenches) {
      for (const char* cat : kCategories)
        for (const char* part : {"f", "t"})
          for (const char* ax : {"x", "y", "z"})
            c.push_back(b.name + "." + part + "_" + cat + "_" + ax);
    }
  }
  return c;
}

std::vector<std::string> TissueColumns(const Model& model, bool contacts) {
  std::vector<std::string> c = {"t"};
  for (const auto& e : model.elements)
    if ((e->kind() == ElementKind::kContact) == contacts)
      for (const auto& n : e->OutputNames()) c.push_back(e->name() + "." + n);
  return c;
}

void ColumnStats::Add(double t, double v) {
  if (!seen || v < min) {
    min = v;
    t_min = t;
  }
  if (!seen || v > max) {
    max = v;
    t_max = t;
  }
  seen = true;
  last = v;
}

namespace {
std::string Header(const std::vector<std::string>& columns) {
  std::string h;
  for (size_t i = 0; i < columns.size(); ++i) h += (i ? "," : "") + columns[i];
  return h + "\n";
}
}  // namespace

void CsvRunWriter::Open(File& f, const std::string& name, std::vector<std::string> columns) {
  f.name = name;
  f.final_path = (std::filesystem::path(out_dir_) / name).string();
  f.partial_path = f.final_path + ".partial";
  f.columns = std::move(columns);
  f.stats.assign(f.columns.size(), ColumnStats{});
}

CsvRunWriter::CsvRunWriter(const Model& model, const std::string& out_dir) : out_dir_(out_dir) {
  auto open = [&](File& f, const std::string& name, std::vector<std::string> cols) {
    Open(f, name, std::move(cols));
    f.fd = ::open(f.partial_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (f.fd < 0)
      throw std::runtime_error("cannot write '" + f.partial_path + "': " + std::strerror(errno));
    f.buffer = Header(f.columns);
    Drain(f);
  };
  open(bodies_, "bodies.csv", BodyColumns(model));
  open(tissues_, "tissues.csv", TissueColumns(model, false));
  if (TissueColumns(model, true).size() > 1)
    open(contacts_, "contacts.csv", TissueColumns(model, true));
}

CsvRunWriter::CsvRunWriter(const Model& model, const std::string& out_dir,
                           const CsvWriterState& resume)
    : out_dir_(out_dir), rows_(resume.rows) {
  Open(bodies_, "bodies.csv", BodyColumns(model));
  Open(tissues_, "tissues.csv", TissueColumns(model, false));
  if (TissueColumns(model, true).size() > 1)
    Open(contacts_, "contacts.csv", TissueColumns(model, true));
  for (File* f : {&bodies_, &tissues_, &contacts_}) {
    if (f->columns.empty()) continue;
    const CsvWriterState::FileState* st = nullptr;
    for (const auto& fs : resume.files)
      if (fs.name == f->name) st = &fs;
    if (!st || st->stats.size() != f->columns.size())
      throw std::runtime_error("the checkpoint has no matching record of " + f->name);
    std::error_code ec;
    if (!std::filesystem::exists(f->partial_path, ec) && std::filesystem::exists(f->final_path, ec))
      std::filesystem::rename(f->final_path, f->partial_path);
    f->fd = ::open(f->partial_path.c_str(), O_RDWR | O_CLOEXEC);
    if (f->fd < 0)
      throw std::runtime_error("cannot reopen '" + f->partial_path + "': " + std::strerror(errno));
    // the header must be this model's: a checkpoint of another case is refused
    const std::string header = Header(f->columns);
    std::string head(header.size(), '\0');
    const ssize_t got = ::pread(f->fd, head.data(), head.size(), 0);
    const off_t size = ::lseek(f->fd, 0, SEEK_END);
    if (got != static_cast<ssize_t>(head.size()) || head != header)
      throw std::runtime_error("'" + f->partial_path + "' has other columns than this case");
    if (size < st->bytes)
      throw std::runtime_error("'" + f->partial_path + "' is shorter (" + std::to_string(size) +
                               " bytes) than at the checkpoint (" + std::to_string(st->bytes) +
                               " bytes)");
    if (::ftruncate(f->fd, st->bytes) != 0 || ::lseek(f->fd, st->bytes, SEEK_SET) < 0)
      throw std::runtime_error("cannot cut '" + f->partial_path + "' back to the checkpoint");
    f->bytes = st->bytes;
    f->stats = st->stats;
  }
}

CsvRunWriter::~CsvRunWriter() {
  for (File* f : {&bodies_, &tissues_, &contacts_})
    if (f->fd >= 0) {
      try {
        Drain(*f);
      } catch (const std::exception&) {  // the file stays .partial: nothing claims it complete
      }
      ::close(f->fd);
    }
}

void CsvRunWriter::Drain(File& f) {
  size_t done = 0;
  while (done < f.buffer.size()) {
    const ssize_t n = ::write(f.fd, f.buffer.data() + done, f.buffer.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw std::runtime_error("write error on '" + f.partial_path + "': " + std::strerror(errno));
    done += static_cast<size_t>(n);
  }
  f.bytes += static_cast<long long>(f.buffer.size());
  f.buffer.clear();
}

void CsvRunWriter::Row(File& file, const std::vector<double>& values) {
  char buf[32];
  for (size_t i = 0; i < values.size(); ++i) {
    const int n =
        std::snprintf(buf, sizeof buf, i ? ",%.10g" : "%.10g", values[i] + 0.0);  // no "-0"
    file.buffer.append(buf, n);
    file.stats[i].Add(values[0], values[i]);
  }
  file.buffer.push_back('\n');
  if (file.buffer.size() >= (1u << 16)) Drain(file);
}

void BodyRow(const Model& model, const Data& data, std::vector<double>& row_) {
  row_.clear();
  row_.push_back(data.t);
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    const BodyKinematics& k = data.kin[i];
    const Vec3 p = OriginPosition(b, k), v = OriginVelocity(b, k), a = OriginAcceleration(b, k);
    const Vec3 cardan = CardanXYZFromRotation(k.R_WB) * (180.0 / kPi);
    Quat q = k.q_WB;
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    for (double x : {p.x(), p.y(),          p.z(),          q.w(),         q.x(), q.y(),
                     q.z(), cardan.x(),     cardan.y(),     cardan.z(),    v.x(), v.y(),
                     v.z(), k.w_WB.x(),     k.w_WB.y(),     k.w_WB.z(),    a.x(), a.y(),
                     a.z(), k.alpha_WB.x(), k.alpha_WB.y(), k.alpha_WB.z()})
      row_.push_back(x);
    if (model.settings.output_wrenches) {
      for (int c = 0; c < kNumCategories; ++c) {
        for (const Vec3* w : {&data.wrench[i].f_W[c], &data.wrench[i].t_W[c]})
          for (int ax = 0; ax < 3; ++ax) row_.push_back((*w)[ax]);
      }
    }
  }
}

void TissueRow(const Model& model, const Data& data, bool contacts, std::vector<double>& row) {
  row.clear();
  row.push_back(data.t);
  for (size_t e = 0; e < model.elements.size(); ++e) {
    if ((model.elements[e]->kind() == ElementKind::kContact) != contacts) continue;
    const int o = model.element_output_offset[e];
    const int n = static_cast<int>(model.elements[e]->OutputNames().size());
    for (int k = 0; k < n; ++k) row.push_back(data.element_out[o + k]);
  }
}

ChannelPicker::ChannelPicker(const Model& model, const std::vector<std::string>& channels) {
  const std::vector<std::string> cols[3] = {BodyColumns(model), TissueColumns(model, false),
                                            TissueColumns(model, true)};
  for (const std::string& name : channels) {
    int file = -1, col = -1;
    for (int f = 0; f < 3 && file < 0; ++f)
      for (size_t c = 1; c < cols[f].size(); ++c)
        if (cols[f][c] == name) file = f, col = static_cast<int>(c);
    if (file < 0)
      throw std::runtime_error("no output channel '" + name +
                               "' (columns of bodies.csv, tissues.csv, contacts.csv)");
    where_.push_back({file, col});
    need_[file] = true;
    const std::string tail = name.size() > 3 ? name.substr(name.size() - 3) : "";
    si_factor_.push_back(file == 0 && (tail == ".rx" || tail == ".ry" || tail == ".rz")
                             ? kPi / 180  // BodyRow writes them × 180/π
                             : 1.0);
  }
}

void ChannelPicker::Pick(const Model& model, const Data& data, std::vector<double>& values) {
  if (need_[0]) BodyRow(model, data, rows_[0]);
  if (need_[1]) TissueRow(model, data, false, rows_[1]);
  if (need_[2]) TissueRow(model, data, true, rows_[2]);
  values.resize(where_.size());
  for (size_t i = 0; i < where_.size(); ++i) values[i] = rows_[where_[i].first][where_[i].second];
}

void CsvRunWriter::Sample(const Model& model, const Data& data) {
  BodyRow(model, data, row_);
  Row(bodies_, row_);
  for (File* f : {&tissues_, &contacts_}) {
    if (f->fd < 0) continue;
    TissueRow(model, data, f == &contacts_, row_);
    Row(*f, row_);
  }
  if (++rows_ % 64 == 0) {  // rows reach the files regularly, so a reader can follow the run
    for (File* f : {&bodies_, &tissues_, &contacts_})
      if (f->fd >= 0) Drain(*f);
  }
}

CsvWriterState CsvRunWriter::Checkpoint() {
  CsvWriterState st;
  st.rows = rows_;
  for (File* f : {&bodies_, &tissues_, &contacts_}) {
    if (f->fd < 0) continue;
    Drain(*f);
    if (::fsync(f->fd) != 0)
      throw std::runtime_error("cannot sync '" + f->partial_path + "': " + std::strerror(errno));
    st.files.push_back({f->name, f->bytes, f->stats});
  }
  return st;
}

std::map<std::string, ColumnStats> CsvRunWriter::Stats() const {
  std::map<std::string, ColumnStats> m;
  for (const File* f : {&bodies_, &tissues_, &contacts_})
    for (size_t i = 1; i < f->columns.size(); ++i) m[f->columns[i]] = f->stats[i];
  return m;
}

void CsvRunWriter::Finish() {
  for (File* f : {&bodies_, &tissues_, &contacts_}) {
    if (f->fd < 0) continue;
    Drain(*f);
    const bool ok = ::close(f->fd) == 0;
    f->fd = -1;
    if (!ok) throw std::runtime_error("write error on '" + f->partial_path + "'");
    std::filesystem::rename(f->partial_path, f->final_path);
  }
}

void WriteFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("write error on '" + tmp + "'");
  }
  std::filesystem::rename(tmp, path);
}

namespace {
// StageTimes::rejected_steps as [{"what", "rejected"}], most first.
nlohmann::json RejectedStepsJson(const StageTimes& p) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& [what, n] : p.rejected_steps) a.push_back({{"what", what}, {"rejected", n}});
  return a;
}
}  // namespace

nlohmann::json ToJson(const RunResult& r) {
  nlohmann::json j;
  j["status"] = r.status;
  j["message"] = r.message;
  j["steps"] = r.steps;
  j["samples"] = r.samples;
  j["t_reached"] = r.t_reached;
  j["dt_min_taken"] = r.dt_min_taken;
  j["dt_max_taken"] = r.dt_max_taken;
  j["warnings"] = r.warnings;
  j["events"] = nlohmann::json::array();
  for (const auto& e : r.events)
    j["events"].push_back({{"t", e.t}, {"element", e.element}, {"what", e.what}});
  if (r.profile.evaluations > 0) {
    const StageTimes& p = r.profile;
    j["profile"] = {{"unit", "s"},
                    {"total", p.total},
                    {"contact_detection", p.contact_detection},
                    {"contact_forces", p.contact_forces},
                    {"tissues", p.tissues},
                    {"kinematics_dynamics", p.kinematics_dynamics},
                    {"integration", p.integration},
                    {"output", p.output},
                    {"evaluations", p.evaluations},
                    {"timed_evaluations", p.timed_evaluations},
                    {"contact_pair_evaluations", p.contact_evaluations},
                    {"contact_full_detections", p.full_detections},
                    {"rejected_steps", RejectedStepsJson(p)},
                    {"note",
                     "wall time by stage; the parts of an evaluation are measured on the timed "
                     "evaluations and scaled to all of them"}};
  }
  j["energy"] = {{"unit", "J"},
                 {"initial", r.energy.initial},
                 {"final", r.energy.final},
                 {"work_in", r.energy.work_in},
                 {"dissipated", r.energy.dissipated},
                 {"balance_max_drift", r.energy.max_drift},
                 {"scale", r.energy.scale},
                 {"note", "balance = kinetic + potential + dissipated - work_in, conserved"}};
  return j;
}

}  // namespace mjm
