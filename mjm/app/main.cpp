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
  return mjm::kExitBadInput;
}
