// mjm laxity and mjm stiffness: the tissue analyses from the command line.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mjm/analysis/joint_analysis.hpp"
#include "mjm/analysis/laxity.hpp"
#include "mjm/app/cli_util.hpp"
#include "mjm/app/commands.hpp"
#include "mjm/case/case_spec.hpp"
#include "mjm/case/units.hpp"
#include "mjm/core/dynamics.hpp"
#include "mjm/io/svg_plot.hpp"
#include "mjm/io/writers.hpp"

namespace fs = std::filesystem;

namespace mjm {

namespace {

int BodyIndex(const Model& m, const std::string& opt, const std::string& name) {
  const int b = m.FindBody(name);
  if (b < 0) throw InputError("command line", {}, opt, "no body named '" + name + "'");
  return b;
}

nlohmann::json MatJson(const Eigen::MatrixXd& M) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int k = 0; k < M.cols(); ++k) row.push_back(M(i, k));
    j.push_back(row);
  }
  return j;
}

}  // namespace

int CmdLaxity(const LaxityOptions& o) {
  return cli::Guard(o.case_path, [&]() -> int {
    const CaseSpec spec = ParseCaseFile(o.case_path);
    const Model model = Compile(spec);
    LaxitySpec s;
    s.body = BodyIndex(model, "--body", o.body);
    if (model.bodies[s.body].kind != BodyKind::kFree)
      throw InputError("command line", {}, "--body", "body '" + o.body + "' is not free");
    s.reference = o.reference.empty() ? -1 : BodyIndex(model, "--reference", o.reference);
    s.moment = !o.force;
    s.direction = cli::Vector("--direction", o.direction, dim::kNone);
    if (s.direction.norm() < 1e-12)
      throw InputError("command line", {}, "--direction", "must not be zero");
    s.max_load = cli::Quantity("--max", o.max, s.moment ? dim::kTorque : dim::kForce);
    if (!(s.max_load > 0)) throw InputError("command line", {}, "--max", "must be positive");
    s.steps = o.steps;
    if (s.steps < 1) throw InputError("command line", {}, "--steps", "must be >= 1");
    s.both_directions = !o.one_sided;
    if (!o.point.empty()) s.p_BoP_B = cli::Vector("--point", o.point, dim::kLength);
    RelaxOptions ro;
    const std::vector<LaxityRow> rows = RunLaxity(model, s, ro);
    fs::create_directories(o.out_dir);
    std::ostringstream csv;
    csv << (s.moment ? "moment_Nm" : "force_N")
        << ",displacement_mm,rotation_deg,dx_mm,dy_mm,dz_mm,rx_deg,ry_deg,rz_deg,converged,"
           "residual_force_N,residual_torque_Nm\n";
    csv.precision(9);
    Plot plot;
    plot.title = std::string("Laxity of ") + o.body +
                 (o.reference.empty() ? "" : " relative to " + o.reference);
    plot.x_label = s.moment ? "rotation about the load direction [deg]"
                            : "displacement along the load direction [mm]";
    plot.y_label = s.moment ? "moment [N·m]" : "force [N]";
    PlotSeries ser;
    ser.label = o.case_path;
    ser.markers = true;
    int unconverged = 0;
    for (const auto& r : rows) {
      const double deg = 180 / kPi;
      csv << r.load << "," << r.displacement * 1e3 << "," << r.rotation * deg << ","
          << r.displacement_R.x() * 1e3 << "," << r.displacement_R.y() * 1e3 << ","
          << r.displacement_R.z() * 1e3 << "," << r.rotation_R.x() * deg << ","
          << r.rotation_R.y() * deg << "," << r.rotation_R.z() * deg << "," << (r.converged ? 1 : 0)
          << "," << r.residual_force << "," << r.residual_torque << "\n";
      ser.x.push_back(s.moment ? r.rotation * deg : r.displacement * 1e3);
      ser.y.push_back(r.load);
      unconverged += r.converged ? 0 : 1;
    }
    plot.series.push_back(ser);
    WriteFileAtomic((fs::path(o.out_dir) / "laxity.csv").string(), csv.str());
    WriteFileAtomic((fs::path(o.out_dir) / "laxity.svg").string(), RenderSvg(plot));
    std::printf("%s: laxity of '%s', %zu load levels, %d not converged\n", o.case_path.c_str(),
                o.body.c_str(), rows.size(), unconverged);
    for (const auto& r : rows)
      std::printf("  %+9.4g %s  ->  %+10.5g mm  %+10.5g deg%s\n", r.load, s.moment ? "N*m" : "N  ",
                  r.displacement * 1e3, r.rotation * 180 / kPi,
                  r.converged ? "" : "  (not converged)");
    std::printf("  outputs: %s/{laxity.csv, laxity.svg}\n", o.out_dir.c_str());
    return unconverged ? kExitRunFailed : kExitOk;
  });
}

int CmdStiffness(const StiffnessOptions& o) {
  return cli::Guard(o.case_path, [&]() -> int {
    const CaseSpec spec = ParseCaseFile(o.case_path);
    const Model model = Compile(spec);
    JointFrame j;
    j.body_a = BodyIndex(model, "--body1", o.body1);
    j.body_b = BodyIndex(model, "--body2", o.body2);
    if (j.body_a == j.body_b)
      throw InputError("command line", {}, "--body2", "must differ from --body1");
    Data d(model);
    InitializeState(model, d);
    const BodyKinematics& ka = d.kin[j.body_a];
    const Body& A = model.bodies[j.body_a];
    // O: a point in body1's frame (default: body2's origin); F: body1's axes (default) or world
    const Vec3 p_WAo = OriginPosition(A, ka);
    j.p_WO = o.point.empty()
                 ? OriginPosition(model.bodies[j.body_b], d.kin[j.body_b])
                 : Vec3(p_WAo + ka.R_WB * cli::Vector("--point", o.point, dim::kLength));
    j.R_WF = o.world_frame ? Mat3::Identity() : ka.R_WB;
    const JointStiffness js = LinearizeJoint(model, d, j);
    const CentreOfStiffness cs = FindCentreOfStiffness(js.K, j);
    const MuscleJointStiffness ms = MuscleStiffness(model, d, j);
    nlohmann::json out;
    out["case"] = o.case_path;
    out["body1"] = o.body1;
    out["body2"] = o.body2;
    out["frame"] = o.world_frame ? "world" : "body1";
    out["point_world_m"] = {j.p_WO.x(), j.p_WO.y(), j.p_WO.z()};
    out["elements"] = js.elements;
    out["units"] = "K: [N/m, N/rad; N*m/m, N*m/rad]; C: the same with *s; order x y z rx ry rz";
    out["stiffness"] = MatJson(js.K);
    out["damping"] = MatJson(js.C);
    out["centre_of_stiffness"] = {
        {"from_point_in_frame_m", {cs.rho_F.x(), cs.rho_F.y(), cs.rho_F.z()}},
        {"world_m", {cs.p_W.x(), cs.p_W.y(), cs.p_W.z()}},
        {"coupling_left", cs.coupling_left},
        {"translational_principal_N_per_m",
         {cs.principal_tt[0], cs.principal_tt[1], cs.principal_tt[2]}},
        {"rotational_principal_Nm_per_rad",
         {cs.principal_rr[0], cs.principal_rr[1], cs.principal_rr[2]}}};
    if (!ms.muscles.empty()) {
      out["muscle_stiffness"] = {
          {"muscles", ms.muscles},
          {"moment_arms_B", MatJson(ms.B)},
          {"forces_N", std::vector<double>(ms.phi.data(), ms.phi.data() + ms.phi.size())},
          {"K_M_N_per_m", std::vector<double>(ms.K_M.data(), ms.K_M.data() + ms.K_M.size())},
          {"Gamma", MatJson(ms.Gamma)},
          {"R", MatJson(ms.R)}};
    }
    const std::string text = out.dump(2) + "\n";
    if (!o.out_file.empty()) WriteFileAtomic(o.out_file, text);
    std::printf(
        "%s: stiffness of '%s' relative to '%s' at (%.6g, %.6g, %.6g) m, %s axes, %zu elements\n",
        o.case_path.c_str(), o.body2.c_str(), o.body1.c_str(), j.p_WO.x(), j.p_WO.y(), j.p_WO.z(),
        o.world_frame ? "world" : "body1", js.elements.size());
    for (int i = 0; i < 6; ++i) {
      std::printf("  ");
      for (int k = 0; k < 6; ++k) std::printf("%12.5g", js.K(i, k));
      std::printf("\n");
    }
    std::printf("  centre of stiffness (world): %.6g %.6g %.6g m, coupling left %.3g\n", cs.p_W.x(),
                cs.p_W.y(), cs.p_W.z(), cs.coupling_left);
    std::printf("  decoupled translational %.5g %.5g %.5g N/m, rotational %.5g %.5g %.5g N*m/rad\n",
                cs.principal_tt[0], cs.principal_tt[1], cs.principal_tt[2], cs.principal_rr[0],
                cs.principal_rr[1], cs.principal_rr[2]);
    if (!ms.muscles.empty())
      std::printf("  muscle-based R = B^T K_M B + Gamma from %zu muscles (see JSON)\n",
                  ms.muscles.size());
    return kExitOk;
  });
}

}  // namespace mjm
