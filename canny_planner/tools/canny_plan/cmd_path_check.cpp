// canny_plan path-check: exact collision check of one segment (thesis §2.4).
// Prints {"colliding", "certified", "first_contact", "intervals", "contacts",
// "undecided", "interpolation"}; see docs/path_checking.md.
#include <memory>
#include <sstream>

#include "canny_planner/collision/path_checker.h"
#include "cli.h"

namespace canny::cli {

std::shared_ptr<const constraints::Constraints> loadRobotAndScene(const Args& args, bool needScene);

namespace {

int runPathCheck(const Args& args, std::ostream& out) {
  args.allowOnly({"urdf", "scene", "joints", "group", "bounds", "from", "to", "joint-linear"});
  const std::vector<double> from = args.doubles("from"), to = args.doubles("to");
  auto con = loadRobotAndScene(args, true);
  const collision::PathChecker checker(con);
  const bool jointLinear = args.has("joint-linear");
  const collision::SegmentReport r = checker.checkJointValues(
      from, to, jointLinear ? collision::Interpolation::JointLinear : collision::Interpolation::Algebraic);
  std::ostringstream o;
  o << "{\"colliding\": " << (r.colliding ? "true" : "false") << ", \"certified\": " << (r.certified ? "true" : "false")
    << ", \"first_contact\": " << (r.firstContact ? jsonNumber(*r.firstContact) : std::string("null"))
    << ", \"interpolation\": " << jsonString(jointLinear ? "joint-linear" : "algebraic") << ", \"intervals\": [";
  for (size_t i = 0; i < r.intervals.size(); ++i)
    o << (i ? ", " : "") << jsonArray({r.intervals[i].first, r.intervals[i].second});
  o << "], \"contacts\": [";
  for (size_t i = 0; i < r.contacts.size(); ++i) {
    const auto& c = r.contacts[i];
    o << (i ? ", " : "") << "{\"s\": " << jsonNumber(c.s) << ", \"type\": " << jsonString(collision::contactTypeName(c.type))
      << ", \"link\": " << jsonString(c.link) << ", \"obstacle\": " << jsonString(c.obstacle)
      << ", \"self_collision\": " << (c.selfCollision ? "true" : "false") << ", \"features\": {\"robot\": "
      << c.featureRobot << ", \"other\": " << c.featureOther << ", \"name\": " << jsonString(c.features) << "}}";
  }
  o << "], \"undecided\": [";
  for (size_t i = 0; i < r.undecided.size(); ++i)
    o << (i ? ", " : "") << jsonArray({r.undecided[i].first, r.undecided[i].second});
  o << "]}";
  out << o.str() << std::endl;
  return 0;
}

const bool reg = registerCommand(
    "path-check",
    {"path-check --urdf R.urdf --scene S.yaml --from v1,... --to w1,... [--joint-linear] [--joints a,b] [--group G.yaml] "
     "[--bounds ...]",
     {"joint-linear"},
     runPathCheck});

} // namespace
} // namespace canny::cli
