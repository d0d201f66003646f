// mjm — musculoskeletal joint modeller, command line.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "mjm/app/commands.hpp"
#include "mjm/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "mjm — musculoskeletal joint modeller: rigid bones joined by tissue elements, "
      "explicit dynamics, no global matrices"};
  app.set_version_flag("--version", std::string("mjm ") + MJM_VERSION);
  app.require_subcommand(1);

  mjm::RunOptions run;
  auto* cmd_run =
      app.add_subcommand("run", "Run a case file and write summary.json, bodies.csv, tissues.csv");
  cmd_run->add_option("case", run.case_path, "Case file (YAML)")->required();
  cmd_run->add_option("-o,--out", run.out_dir, "Output folder")->required();
  cmd_run->add_flag("-q,--quiet", run.quiet, "No progress bar");
  cmd_run->add_flag("--overwrite", run.overwrite,
                    "Replace the outputs of an earlier run in the folder");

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
  if (*cmd_run) return mjm::CmdRun(run);
  if (*cmd_val) return mjm::CmdValidate(validate_case);
  if (*cmd_lax) return mjm::CmdLaxity(lax);
  if (*cmd_stf) return mjm::CmdStiffness(stf);
  return mjm::kExitBadInput;
}
