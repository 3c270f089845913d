// canny_plan check: is a configuration (joint values, group order, radians
// and metres) free? Prints {"free", "rho", "critical", "certainty"}.
#include <memory>
#include <sstream>

#include "canny_planner/constraints/constraints.h"
#include "cli.h"

namespace canny::cli {

std::shared_ptr<const constraints::Constraints> loadRobotAndScene(const Args& args, bool needScene);

namespace {

int runCheck(const Args& args, std::ostream& out) {
  args.allowOnly({"urdf", "scene", "joints", "group", "bounds", "joint-values"});
  const std::vector<double> values = args.doubles("joint-values");
  auto con = loadRobotAndScene(args, true);
  const constraints::Evaluation ev = con->evaluate(con->space().toCoordinates(values));
  std::ostringstream o;
  o << "{\"free\": " << (ev.free ? "true" : "false") << ", \"rho\": " << jsonNumber(ev.rho)
    << ", \"certainty\": " << jsonString(toString(ev.certainty)) << ", \"critical\": [";
  for (size_t i = 0; i < ev.critical.size(); ++i) {
    const auto& c = ev.critical[i];
    o << (i ? ", " : "") << "{\"type\": " << jsonString(constraints::primitiveTypeName(c.primitive.type))
      << ", \"link\": " << jsonString(c.link) << ", \"obstacle\": " << jsonString(c.other)
      << ", \"features\": [" << c.primitive.a << ", " << c.primitive.b << "], \"value\": " << jsonNumber(c.value)
      << ", \"name\": " << jsonString(c.name) << "}";
  }
  o << "]}";
  out << o.str() << std::endl;
  return 0;
}

const bool reg = registerCommand(
    "check", {"check --urdf R.urdf --scene S.yaml --joint-values v1,v2,... [--joints a,b] [--group G.yaml] [--bounds ...]",
              {},
              runCheck});

} // namespace
} // namespace canny::cli
