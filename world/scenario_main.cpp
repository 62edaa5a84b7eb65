// swirl_scenario: makes scenarios and checks them.
//   swirl_scenario generate KIND [--agents N] [--seed S] ... [-o FILE]   writes scenario YAML (stdout by default)
//   swirl_scenario check FILE...                                        validates; prints every warning
// Exit status: 0 when valid (warnings included), 2 for bad input, 1 for other failures.

#include "swirl/generators.hpp"
#include "swirl/scenario.hpp"

#include "swirl/cli.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"swirl_scenario: generate and check swirl scenarios"};
  app.require_subcommand(1);
  swirl::GeneratorOptions g;
  std::string out;
  CLI::App* generate = app.add_subcommand("generate", "write a seeded, reproducible scene as scenario YAML");
  generate->footer("Kinds:\n" + swirl::generatorHelp());
  generate->add_option("kind", g.kind, "the scene")->required()->check(CLI::IsMember(swirl::generatorKinds()));
  generate->add_option("--agents,-n", g.agents, "how many discs")->check(CLI::Range(1, 100000));
  generate->add_option("--seed,-s", g.seed, "random seed: the same seed gives the same scene");
  generate->add_option("--radius", g.radius, "disc radius rho [m]")->check(swirl::cli::positive());
  generate->add_option("--delta", g.delta, "interaction shell width delta, also the sensing range [m]")
      ->check(swirl::cli::positive());
  generate->add_option("--cells", g.cells, "maze: cells per side; rooms: rooms per side")->check(CLI::Range(2, 64));
  generate->add_option("--passage-scale", g.passage_scale,
                       "corridors, doors and maze cells as a multiple of the width eq. 23 needs (< 1 breaks it)")
      ->check(swirl::cli::positive());
  generate->add_option("--dt", g.dt, "run.dt [s] (default: the scene's own)")->check(swirl::cli::positive());
  generate->add_option("--name", g.name, "scenario name");
  generate->add_option("--model", g.model, "every agent's motion model (default single_integrator)")
      ->check(CLI::IsMember(swirl::motionModels()));
  generate->add_option("--max-acceleration", g.max_acceleration, "a robot's acceleration limit [m/s^2]")
      ->check(swirl::cli::positive());
  generate->add_option("--max-turn-rate", g.max_turn_rate, "a unicycle's turn-rate limit [rad/s]")
      ->check(swirl::cli::positive());
  generate->add_option("--max-angular-acceleration", g.max_angular_acceleration,
                       "a unicycle's angular acceleration limit [rad/s^2]")
      ->check(swirl::cli::positive());
  generate->add_flag("--reverse", g.reverse, "unicycles may drive backwards");
  generate->add_option("--shape", g.shape,
                       "every agent's body (default disc): a capsule or a box has the bounding radius --radius and "
                       "lies along its way")
      ->check(CLI::IsMember(swirl::bodyShapes()));
  generate->add_option("--aspect", g.aspect, "a capsule's or box's width over its length, in (0, 1) (default 0.5)")
      ->check(CLI::Range(0.0, 1.0));
  generate->add_option("--out,-o", out, "file to write (default: standard output)");

  std::vector<std::string> files;
  CLI::App* check = app.add_subcommand("check", "validate scenario files and print the paper's conditions that fail");
  check->add_option("files", files, "scenario YAML files")->required()->check(CLI::ExistingFile);
  bool quiet = false;
  check->add_flag("--quiet,-q", quiet, "print only warnings and errors");
  if (const auto stop = swirl::cli::parse(app, argc, argv)) return *stop;

  return swirl::cli::exitStatusOf([&] {
    if (*generate) {
      std::string text;
      try {
        text = swirl::generateScenario(g);
      } catch (const swirl::GeneratorError& e) {
        std::cerr << "error: swirl_scenario generate: " << e.what() << "\n";
        return 2;
      }
      // The generated text must load; its warnings are the user's to see.
      const swirl::Scenario s = swirl::parseScenario(text, out.empty() ? "(generated)" : out);
      for (const std::string& w : s.warnings) std::cerr << "warning: " << w << "\n";
      if (out.empty()) {
        std::cout << text;
        return 0;
      }
      std::ofstream f(out);
      f << text;
      f.close();
      if (!f) throw std::runtime_error("cannot write " + out);
      std::cerr << "wrote " << out << " (" << s.agents.size() << " agents, " << s.obstacles.size() << " obstacles)\n";
      return 0;
    }
    for (const std::string& file : files) {
      const swirl::Scenario s = swirl::loadScenario(file);
      for (const std::string& w : s.warnings) std::cout << "warning: " << w << "\n";
      if (!quiet)
        std::cout << file << ": valid; " << s.agents.size() << " agents, " << s.obstacles.size() << " obstacles, "
                  << s.warnings.size() << " warning(s)\n";
    }
    return 0;
  });
}
