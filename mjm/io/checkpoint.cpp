#include "mjm/io/checkpoint.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace mjm {

namespace {

constexpr const char* kFormat = "mjm checkpoint 2";  // 2: the PI step control's error

// JSON has no infinity: ±inf travel as strings (e.g. the smallest step before any was taken).
nlohmann::json Num(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}
double Num(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  throw std::runtime_error("'" + s + "' is not a number");
}

nlohmann::json StatsJson(const std::vector<ColumnStats>& stats) {
  nlohmann::json a = nlohmann::json::array();
  for (const ColumnStats& c : stats)
    a.push_back({Num(c.min), Num(c.max), Num(c.t_min), Num(c.t_max), c.seen, Num(c.last)});
  return a;
}
std::vector<ColumnStats> StatsFrom(const nlohmann::json& a) {
  std::vector<ColumnStats> v;
  for (const auto& e : a)
    v.push_back({Num(e.at(0)), Num(e.at(1)), Num(e.at(2)), Num(e.at(3)), e.at(4).get<bool>(),
                 Num(e.at(5))});
  return v;
}

nlohmann::json ResultJson(const RunResult& r) {
  return {{"status", r.status},
          {"message", r.message},
          {"steps", r.steps},
          {"samples", r.samples},
          {"t_reached", Num(r.t_reached)},
          {"dt_min_taken", Num(r.dt_min_taken)},
          {"dt_max_taken", Num(r.dt_max_taken)},
          {"energy",
           {Num(r.energy.initial), Num(r.energy.final), Num(r.energy.work_in),
            Num(r.energy.dissipated), Num(r.energy.max_drift), Num(r.energy.scale)}},
          {"warnings", r.warnings}};
}
RunResult ResultFrom(const nlohmann::json& j) {
  RunResult r;
  r.status = j.at("status").get<std::string>();
  r.message = j.at("message").get<std::string>();
  r.steps = j.at("steps").get<long>();
  r.samples = j.at("samples").get<long>();
  r.t_reached = Num(j.at("t_reached"));
  r.dt_min_taken = Num(j.at("dt_min_taken"));
  r.dt_max_taken = Num(j.at("dt_max_taken"));
  const auto& e = j.at("energy");
  r.energy = {Num(e.at(0)), Num(e.at(1)), Num(e.at(2)), Num(e.at(3)), Num(e.at(4)), Num(e.at(5))};
  r.warnings = j.at("warnings").get<std::vector<std::string>>();
  return r;
}

nlohmann::json EventsJson(const std::vector<ElementEvent>& events) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& e : events) a.push_back({Num(e.t), e.element, e.what});
  return a;
}
std::vector<ElementEvent> EventsFrom(const nlohmann::json& a) {
  std::vector<ElementEvent> v;
  for (const auto& e : a)
    v.push_back({Num(e.at(0)), e.at(1).get<std::string>(), e.at(2).get<std::string>()});
  return v;
}

}  // namespace

std::string FileDigest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64 offset basis
  char buf[1 << 14];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ull;  // FNV prime
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

void WriteCheckpoint(const std::string& path, const Checkpoint& c) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["case_digest"] = c.case_digest;
  j["num_states"] = c.num_states;
  j["wall_s"] = c.wall_s;
  const SimulatorState& s = c.sim;
  nlohmann::json x = nlohmann::json::array(), d = nlohmann::json::array();
  for (Eigen::Index i = 0; i < s.x.size(); ++i) x.push_back(Num(s.x[i]));
  for (double v : s.discrete) d.push_back(Num(v));
  j["state"] = {{"t", Num(s.t)},
                {"x", x},
                {"discrete", d},
                {"events", EventsJson(s.events)},
                {"sample_index", s.sample_index},
                {"h_adaptive", Num(s.h_adaptive)},
                {"err_adaptive", Num(s.err_adaptive)},
                {"energy_balance0", Num(s.energy_balance0)},
                {"result", ResultJson(s.result)}};
  nlohmann::json files = nlohmann::json::array();
  for (const auto& f : c.csv.files)
    files.push_back({{"name", f.name}, {"bytes", f.bytes}, {"stats", StatsJson(f.stats)}});
  j["csv"] = {{"rows", c.csv.rows}, {"files", files}};
  j["extra"] = c.extra;
  WriteFileAtomic(path, j.dump() + "\n");
}

Checkpoint ReadCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error(path + ": no checkpoint to resume from (run with --checkpoint-every)");
  Checkpoint c;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("format") != kFormat)
      throw std::runtime_error("not a checkpoint of this mjm ('" + j.at("format").dump() + "')");
    c.case_digest = j.at("case_digest").get<std::string>();
    c.num_states = j.at("num_states").get<int>();
    c.wall_s = j.at("wall_s").get<double>();
    const auto& s = j.at("state");
    c.sim.t = Num(s.at("t"));
    const auto& x = s.at("x");
    c.sim.x.resize(static_cast<Eigen::Index>(x.size()));
    for (size_t i = 0; i < x.size(); ++i) c.sim.x[static_cast<Eigen::Index>(i)] = Num(x[i]);
    for (const auto& v : s.at("discrete")) c.sim.discrete.push_back(Num(v));
    c.sim.events = EventsFrom(s.at("events"));
    c.sim.sample_index = s.at("sample_index").get<long>();
    c.sim.h_adaptive = Num(s.at("h_adaptive"));
    c.sim.err_adaptive = Num(s.at("err_adaptive"));
    c.sim.energy_balance0 = Num(s.at("energy_balance0"));
    c.sim.result = ResultFrom(s.at("result"));
    c.csv.rows = j.at("csv").at("rows").get<long>();
    for (const auto& f : j.at("csv").at("files"))
      c.csv.files.push_back({f.at("name").get<std::string>(), f.at("bytes").get<long long>(),
                             StatsFrom(f.at("stats"))});
    c.extra = j.at("extra");
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": damaged checkpoint: " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": damaged checkpoint: " + e.what());
  }
  return c;
}

}  // namespace mjm
