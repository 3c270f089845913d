// canny_plan: the ROS-free command line front end of the core library.
// Every subcommand prints one JSON object on stdout. Exit status: 0 when the
// command ran (whatever its answer), 2 for a bad command line, 1 for an input
// error (bad URDF, scene, joint values), with {"error": ...} on stdout.

#include <iostream>

#include "cli.h"

int main(int argc, char** argv) {
  using namespace canny::cli;
  const auto& cmds = commands();
  std::string name = argc > 1 ? argv[1] : "help";
  if (name == "help" || name == "--help" || name == "-h" || !cmds.count(name)) {
    std::ostream& o = (name == "help" || name == "--help" || name == "-h") ? std::cout : std::cerr;
    o << "usage: canny_plan <command> [flags]\ncommands:\n";
    for (const auto& kv : cmds) o << "  " << kv.second.usage << "\n";
    return cmds.count(name) || name == "help" || name == "--help" || name == "-h" ? 0 : 2;
  }
  const Command& cmd = cmds.at(name);
  try {
    Args args(std::vector<std::string>(argv + 2, argv + argc), cmd.booleanFlags);
    return cmd.run(args, std::cout);
  } catch (const UsageError& e) {
    std::cout << "{\"error\": " << jsonString(e.what()) << ", \"kind\": \"usage\"}" << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cout << "{\"error\": " << jsonString(e.what()) << ", \"kind\": \"input\"}" << std::endl;
    return 1;
  }
}
