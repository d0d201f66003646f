// mjm — musculoskeletal joint modeller, command line.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "mjm/app/commands.hpp"
#include "mjm/io/data_path.hpp"
#include "mjm/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "mjm — musculoskeletal joint modeller: rigid bones joined by tissue elements, "
      "explicit dynamics, no global matrices"};
  app.set_version_flag("--version", std::string("mjm ") + MJM_VERSION);
  app.require_subcommand(1);
  std::string data_dir;  // "shared:" in case paths (README "Data"); also MJM_DATA_DIR
  app.add_option("--data-dir", data_dir,
                 "The shared data folder that 'shared:' paths name (default: $MJM_DATA_DIR, "
                 "else the 'shared' folder beside the project)");
  app.fallthrough();  // --data-dir also after the subcommand

  mjm::RunOptions run;
  auto* cmd_run =
      app.add_subcommand("run", "Run a case file and write summary.json, bodies.csv, tissues.csv");
  cmd_run->add_option("case", run.case_path, "Case file (YAML)")->required();
  cmd_run->add_option("-o,--out", run.out_dir, "Output folder")->required();
  cmd_run->add_flag("-q,--quiet", run.quiet, "No progress bar");
  cmd_run->add_flag("--vtk", run.vtk,
                    "Also write OUT/vtk/*.vtp (meshes with contact pressure) and "
                    "OUT/vtk/series.pvd for ParaView");
  cmd_run->add_flag("--overwrite", run.overwrite,
                    "Replace the outputs of an earlier run in the folder");
  cmd_run
      ->add_option("--checkpoint-every", run.checkpoint_every,
                   "Write OUT/checkpoint.json every this many seconds of simulated time [s]")
      ->check(CLI::PositiveNumber);
  cmd_run->add_flag("--resume", run.resume,
                    "Continue an interrupted or killed run in OUT from its last checkpoint "
                    "(same case file; the result is identical to an uninterrupted run)");
  cmd_run
      ->add_option("--threads", run.threads,
                   "Threads for each evaluation's contact detections (default 1); the outputs "
                   "are the same bit for bit with any number")
      ->check(CLI::Range(1, 64));

  mjm::SweepOptions sweep;
  auto* cmd_sweep = app.add_subcommand(
      "sweep",
      "Run a base case over a parameter grid or a Latin hypercube sample, in parallel, and "
      "tabulate chosen outputs (OUT/table.csv, OUT/sweep.json)");
  cmd_sweep->add_option("sweep", sweep.sweep_file, "Sweep file (YAML)");
  cmd_sweep->add_option("-o,--out", sweep.out_dir, "Output folder");
  cmd_sweep->add_option("--threads", sweep.threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd_sweep->add_option("--shard", sweep.shard,
                        "I/N: run only the variants with index % N == I (0 <= I < N), e.g. "
                        "one task of a Slurm job array");
  cmd_sweep->add_flag("--overwrite", sweep.overwrite, "Replace an earlier sweep's table");
  auto* cmd_gather = cmd_sweep->add_subcommand(
      "gather", "Merge the tables of a sharded sweep's folders into one (checks completeness)");
  cmd_gather->add_option("shards", sweep.gather_dirs, "Output folders of the shards")->required();
  cmd_gather->add_option("-o,--out", sweep.out_dir, "Output folder")->required();
  cmd_gather->add_flag("--overwrite", sweep.overwrite, "Replace an earlier table");

  mjm::DiagnoseOptions diag;
  auto* cmd_diag = app.add_subcommand(
      "diagnose",
      "Find where a case disagrees with measured channels, name the missing effect, add it with "
      "fitted parameters and show the gap shrink (OUT/diagnosis.json, report.md, plots; "
      "CASE.diagnosed.yaml beside the case)");
  cmd_diag->add_option("case", diag.case_path, "Case file (YAML)")->required();
  cmd_diag->add_option("--measured", diag.measured, "Measured channels (YAML mapping)")->required();
  cmd_diag->add_option("--effects", diag.effects,
                       "Only these candidates (comma list of ids or families, e.g. "
                       "damping,mass:head; A+B one candidate with shared values at several "
                       "targets, e.g. limit:C6C7+C7T1.ry)");
  cmd_diag->add_option("-o,--out", diag.out_dir, "Output folder (default CASE.diagnose/)");
  cmd_diag->add_option("--threads", diag.threads, "Worker threads (default: all cores)");
  cmd_diag->add_option("--max-effects", diag.max_effects, "Effects added at most")
      ->capture_default_str();
  cmd_diag->add_flag("--overwrite", diag.overwrite, "Replace an earlier diagnosis");
  bool diag_quiet = false;
  cmd_diag->add_flag("-q,--quiet", diag_quiet,
                     "No progress lines on stderr (the baseline, each candidate's fit as it ends)");

  mjm::RegressOptions reg;
  auto* cmd_reg = app.add_subcommand(
      "regress",
      "Run a case and compare its CSV outputs with golden files within per-column tolerances "
      "(exit 1 on a difference)");
  cmd_reg->add_option("case", reg.case_path, "Case file (YAML)")->required();
  cmd_reg->add_option("--golden", reg.golden_dir, "Folder of golden CSVs and tolerances.yaml")
      ->required();
  cmd_reg->add_flag("--update", reg.update,
                    "Write the golden files from this run (and default tolerances if none)");

  mjm::CompareOptions cmp;
  auto* cmd_cmp = app.add_subcommand(
      "compare",
      "Compare a run's outputs with measured reference channels (peaks, NRMSE, corridors, "
      "the ISO/TS 18571 rating and its sub-scores; compare.json, SVG plots, report.html)");
  cmd_cmp->add_option("run", cmp.run_dir, "Output folder of `mjm run`")->required();
  cmd_cmp->add_option("--reference", cmp.reference, "Reference channels (YAML)")->required();
  cmd_cmp->add_option("-o,--out", cmp.out_dir, "Output folder (default RUN/compare)");

  mjm::CalibrateOptions cal;
  auto* cmd_cal = app.add_subcommand(
      "calibrate",
      "Adjust tabulated bushing laws so each motion segment (bushing + ligaments) follows a "
      "measured moment-rotation curve; corridor checks (calibration.json, SVG plots)");
  cmd_cal->add_option("spec", cal.spec, "Calibration file (YAML)")->required();
  cmd_cal->add_option("-o,--out", cal.out_dir, "Output folder")->required();
  cmd_cal->add_flag("--check", cal.check,
                    "Evaluate the case as written against the targets and corridors (exit 1 if "
                    "outside)");
  cmd_cal->add_flag("--update", cal.update,
                    "Write the calibrated laws into the CSV files the case's table laws name");
  cmd_cal->add_option("--iterations", cal.max_iterations, "Most fixed-point iterations")
      ->capture_default_str();
  cmd_cal->add_option(
      "--only", cal.only,
      "Run only this joint (its tissue's name: every axis; TISSUE:AXIS: one) or check (its "
      "name); repeatable");

  std::string validate_case;
  auto* cmd_val = app.add_subcommand(
      "validate", "Check a case file (syntax, units, physics, stability) without running it");
  cmd_val->add_option("case", validate_case, "Case file (YAML)")->required();

  mjm::LaxityOptions lax;
  auto* cmd_lax = app.add_subcommand("laxity",
                                     "Quasi-static laxity test: step a force or moment on a body, "
                                     "record displacement and rotation (CSV + SVG)");
  cmd_lax->add_option("case", lax.case_path, "Case file (YAML)")->required();
  cmd_lax->add_option("-o,--out", lax.out_dir, "Output folder")->required();
  cmd_lax->add_option("--body", lax.body, "Loaded (free) body")->required();
  cmd_lax->add_option(
      "--reference", lax.reference,
      "Body whose frame gives the direction and measures the motion (default: world)");
  cmd_lax->add_flag("--force", lax.force, "Apply a force (default: a moment)");
  cmd_lax
      ->add_option("--direction", lax.direction, "Load direction \"x y z\" in the reference frame")
      ->capture_default_str();
  cmd_lax->add_option("--max", lax.max, "Largest load, with unit (\"3.5 N*m\", \"50 N\")")
      ->required();
  cmd_lax->add_option("--steps", lax.steps, "Load levels per direction")->capture_default_str();
  cmd_lax->add_option(
      "--point", lax.point,
      "Force point / measured point on the body, \"x y z unit\" (default: body origin)");
  cmd_lax->add_flag("--one-sided", lax.one_sided, "Only positive loads");

  mjm::StiffnessOptions stf;
  auto* cmd_stf = app.add_subcommand("stiffness",
                                     "Linearised 6x6 joint stiffness and damping, centre of "
                                     "stiffness, muscle-based stiffness at the initial pose");
  cmd_stf->add_option("case", stf.case_path, "Case file (YAML)")->required();
  cmd_stf->add_option("--body1", stf.body1, "Reference body (held)")->required();
  cmd_stf->add_option("--body2", stf.body2, "Moving body")->required();
  cmd_stf->add_option("--point", stf.point,
                      "Point O in body1's frame, \"x y z unit\" (default: body2's origin)");
  cmd_stf->add_flag("--world", stf.world_frame, "Express in world axes (default: body1's axes)");
  cmd_stf->add_option("-o,--out", stf.out_file, "Write the results as JSON");

  mjm::MeshOptions mesh;
  auto* cmd_mesh = app.add_subcommand(
      "mesh", "Bone surfaces: point cloud to closed remeshed mesh, checks, mass properties");
  cmd_mesh->require_subcommand(1);
  auto unit_opt = [&](CLI::App* c) {
    c->add_option("--unit", mesh.unit,
                  "Length unit of the file's coordinates (default m; digitisers often export mm)");
  };
  auto* m_rec = cmd_mesh->add_subcommand(
      "reconstruct",
      "Point cloud (.xyz .txt .csv .ply .off .igs) to a closed, outward, remeshed surface");
  m_rec->add_option("points", mesh.input, "Point cloud file")->required();
  m_rec->add_option("-o,--out", mesh.output, "Output mesh (.stl .obj .ply .off)")->required();
  m_rec->add_option("--method", mesh.method, "auto | advancing_front | scale_space | poisson")
      ->capture_default_str();
  m_rec->add_option("--edge", mesh.edge,
                    "One edge length for the whole surface, with unit (default: from the cloud, "
                    "1.5 x its mean point spacing where it is curved, up to 6 x where it is flat)");
  m_rec->add_option("--fine", mesh.fine,
                    "A box where the edge stays the finest (an articular surface): \"x0,y0,z0,"
                    "x1,y1,z1 mm\", corners in the cloud's coordinates; repeatable");
  m_rec->add_flag("--uniform", mesh.uniform,
                  "Without --edge: 1.5 x the mean point spacing everywhere, not following the "
                  "curvature");
  m_rec->add_option("--outliers", mesh.outliers_percent, "Percentage of points removed as outliers")
      ->capture_default_str();
  m_rec->add_option("--grid", mesh.grid, "Grid simplification cell, with unit");
  m_rec->add_option("--wlop", mesh.wlop_percent, "WLOP simplification: percentage of points kept");
  m_rec->add_flag("--no-smooth", mesh.no_smooth, "Skip jet smoothing");
  m_rec->add_option("--max-triangles", mesh.max_triangles,
                    "Decimate to at most this many triangles");
  m_rec->add_flag("--json", mesh.json, "Also write OUT.json with the quality report");
  m_rec->add_flag("-q,--quiet", mesh.quiet, "No progress");
  unit_opt(m_rec);
  auto* m_rem = cmd_mesh->add_subcommand(
      "remesh", "Repair (orientation, holes, stray parts) and remesh isotropically");
  m_rem->add_option("mesh", mesh.input, "Mesh file")->required();
  m_rem->add_option("-o,--out", mesh.output, "Output mesh")->required();
  m_rem->add_option("--edge", mesh.edge, "Target edge length, with unit");
  m_rem->add_option("--max-triangles", mesh.max_triangles,
                    "Decimate to at most this many triangles");
  unit_opt(m_rem);
  auto* m_chk = cmd_mesh->add_subcommand("check",
                                         "Quality: closedness, manifoldness, orientation, "
                                         "self-intersections, angles, distance to points");
  m_chk->add_option("mesh", mesh.input, "Mesh file")->required();
  m_chk->add_option("--points", mesh.points_file, "Point cloud to measure the distance from");
  m_chk->add_flag("--json", mesh.json, "JSON on stdout");
  unit_opt(m_chk);
  auto* m_cmp = cmd_mesh->add_subcommand(
      "compare", "Distances between two surfaces both ways (points drawn on each), areas, volumes");
  m_cmp->add_option("mesh", mesh.input, "Mesh file (e.g. a reconstruction)")->required();
  m_cmp->add_option("reference", mesh.reference, "Mesh file (e.g. its source)")->required();
  m_cmp->add_option("--samples", mesh.samples, "Points drawn on each surface")
      ->capture_default_str();
  m_cmp->add_option("--seed", mesh.seed, "Random seed")->capture_default_str();
  m_cmp->add_flag("--json", mesh.json, "JSON on stdout");
  unit_opt(m_cmp);
  auto* m_prp = cmd_mesh->add_subcommand(
      "props", "Volume, mass, centre of mass, inertia and principal axes of a closed mesh");
  m_prp->add_option("mesh", mesh.input, "Mesh file")->required();
  m_prp->add_option("--density", mesh.density, "Density with unit, e.g. \"1140 kg/m^3\"")
      ->required();
  m_prp->add_flag("--json", mesh.json, "JSON on stdout");
  unit_opt(m_prp);
  auto* m_syn = cmd_mesh->add_subcommand(
      "synth",
      "Synthetic point cloud: sphere:R, ellipsoid:a,b,c, capsule:r,L, ulna, radius (lengths in "
      "m); with --mesh the exact tessellation of sphere:R or cup:r_inner,r_outer");
  m_syn->add_option("shape", mesh.input, "Shape")->required();
  m_syn->add_option("-o,--out", mesh.output, "Output .xyz")->required();
  m_syn->add_option("--points", mesh.points, "Number of surface points")->capture_default_str();
  m_syn->add_option("--noise", mesh.noise, "Gaussian noise sigma, with unit");
  m_syn->add_option("--outliers", mesh.outliers_percent, "Outliers as a percentage of the points");
  m_syn->add_option("--seed", mesh.seed, "Random seed")->capture_default_str();
  m_syn->add_flag("--mesh", mesh.exact_mesh,
                  "Write the tessellated shape (.stl/.obj/.ply/.off) instead of a point cloud");
  m_syn->add_option("--edge", mesh.edge, "With --mesh: edge length, with unit (default 1 mm)");
  unit_opt(m_syn);

  auto* m_dig = cmd_mesh->add_subcommand(
      "digitise",
      "Simulated digitising arm: a noisy point cloud of a closed mesh where a "
      "ball-tipped stylus reaches (.xyz .ply .igs)");
  m_dig->add_option("mesh", mesh.input, "Closed mesh file")->required();
  m_dig->add_option("-o,--out", mesh.output, "Output cloud (.xyz .ply .igs)")->required();
  m_dig->add_option("--points", mesh.points, "Points kept")->capture_default_str();
  m_dig->add_option("--noise", mesh.noise, "Gaussian noise per coordinate, with unit (0.05 mm)");
  m_dig
      ->add_option("--outliers", mesh.digitise_outliers_percent,
                   "Outliers off the surface, percentage of the points")
      ->capture_default_str();
  m_dig
      ->add_option("--outlier-distance", mesh.outlier_distance,
                   "Largest distance of an outlier off the surface")
      ->capture_default_str();
  m_dig->add_option("--stylus", mesh.stylus, "Radius of the stylus ball (0: reaches everywhere)")
      ->capture_default_str();
  m_dig->add_option("--missed-patch", mesh.missed_patch,
                    "Radius of a patch the operator missed, around a random point (default none)");
  m_dig->add_option("--seed", mesh.seed, "Random seed")->capture_default_str();
  unit_opt(m_dig);

  mjm::ImportOsimOptions osim;
  auto* cmd_imp = app.add_subcommand("import", "Import a model from another tool's format");
  cmd_imp->require_subcommand(1);
  auto* imp_osim = cmd_imp->add_subcommand(
      "osim",
      "An OpenSim model (.osim, version 4) as a case: bodies, meshes, joints as penalty joints "
      "or bushings, muscles, springs, ligaments, bushings, coordinate limits; what is not "
      "imported is listed in import_report.md and in the case");
  imp_osim->add_option("model", osim.model, "OpenSim model (.osim)")->required();
  imp_osim
      ->add_option("-o,--out", osim.out_case,
                   "Case to write (CASE.yaml; meshes in "
                   "CASE_geometry/, import_report.md beside it)")
      ->required();
  imp_osim->add_option("--geometry-dir", osim.geometry_dirs,
                       "A folder of the model's mesh files (after the model's folder, its "
                       "Geometry/ and ../../Geometry)");
  imp_osim->add_flag("--no-geometry", osim.no_geometry, "Import without the meshes");
  imp_osim
      ->add_option("--joint-frequency", osim.joint_frequency,
                   "Penalty joints' natural frequency with the child body [Hz]")
      ->capture_default_str();
  imp_osim
      ->add_option("--joint-damping-ratio", osim.joint_damping_ratio,
                   "Penalty joints' damping ratio")
      ->capture_default_str();
  imp_osim->add_option("--t-end", osim.t_end, "The case's t_end [s]")->capture_default_str();
  imp_osim->add_flag("--overwrite", osim.overwrite, "Replace an earlier import");
  mjm::ExportOpensimOptions exp;
  auto* cmd_exp = app.add_subcommand("export", "Write a run's results in another tool's format");
  cmd_exp->require_subcommand(1);
  auto* exp_os = cmd_exp->add_subcommand(
      "opensim",
      "OpenSim Storage files: bodies.sto (each body's origin and X-Y-Z angles in ground) and, "
      "for a case from mjm import osim, coordinates.mot (the model's coordinates)");
  exp_os->add_option("run", exp.run_dir, "Output folder of `mjm run`")->required();
  exp_os->add_option("-o,--out", exp.out_dir, "Output folder (default RUN/opensim)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "mjm: %s (see mjm --help)\n", e.what());
    return mjm::kExitBadInput;
  }
  if (!data_dir.empty()) mjm::SetSharedDataDir(data_dir);
  if (*cmd_run) return mjm::CmdRun(run);
  if (*cmd_gather) return mjm::CmdSweepGather(sweep);
  if (*cmd_diag) {
    diag.progress = !diag_quiet;
    return mjm::CmdDiagnose(diag);
  }
  if (*cmd_sweep) {
    if (sweep.sweep_file.empty() || sweep.out_dir.empty()) {
      std::fprintf(stderr, "mjm sweep: name a sweep file and -o OUT (see mjm sweep --help)\n");
      return mjm::kExitBadInput;
    }
    return mjm::CmdSweep(sweep);
  }
  if (*cmd_val) return mjm::CmdValidate(validate_case);
  if (*cmd_lax) return mjm::CmdLaxity(lax);
  if (*cmd_cal) return mjm::CmdCalibrate(cal);
  if (*cmd_mesh) {
    for (auto* sub : {m_rec, m_rem, m_chk, m_prp, m_syn, m_dig, m_cmp})
      if (*sub) mesh.action = sub->get_name();
    if (mesh.action == "synth" && !m_syn->count("--outliers")) mesh.outliers_percent = 0;
    return mjm::CmdMesh(mesh);
  }
  if (*cmd_stf) return mjm::CmdStiffness(stf);
  if (*cmd_reg) return mjm::CmdRegress(reg);
  if (*cmd_cmp) return mjm::CmdCompare(cmp);
  if (*imp_osim) return mjm::CmdImportOsim(osim);
  if (*exp_os) return mjm::CmdExportOpensim(exp);
  return mjm::kExitBadInput;
}
